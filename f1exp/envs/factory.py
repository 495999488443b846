"""Build a RaceEnv from the composed config: the one place env objects are instantiated."""

from __future__ import annotations

from functools import partial

from hydra.utils import instantiate
from omegaconf import DictConfig

from f1exp.envs.actions import ActionScaler
from f1exp.envs.race_env import AUTO, EpisodeRules, RaceEnv
from f1exp.envs.rewards import Reward
from f1exp.sensors.lidar import LidarSensor
from f1exp.sensors.observation import ObservationContract
from f1exp.sim.frames import FrameDrawer, FrameStyle


def build_lidar(env_cfg: DictConfig) -> LidarSensor:
    """The simulated sensor: the contract's beam geometry with env.lidar.noise_std's noise."""
    scan = ObservationContract.from_env(env_cfg).scan
    return LidarSensor(
        beams=scan.beams,
        fov=scan.fov,
        max_range=scan.max_range,
        min_range=scan.min_range,
        noise_std=float(env_cfg.lidar.noise_std),
        offset=scan.offset,
    )


def contract_actions(contract: ObservationContract) -> ActionScaler:
    """The contract's action envelope as the scaler the env, the policies and the ROS node use."""
    return ActionScaler(steer_max=contract.steer_max, v_min=contract.v_min, v_max=contract.v_max)


def build_actions(env_cfg: DictConfig) -> ActionScaler:
    return contract_actions(ObservationContract.from_env(env_cfg))


def build_track(track_cfg: DictConfig, seed: int | None = None):
    """Instantiate the track; `seed` replaces track.seed (random tracks regenerated per episode;
    a track without a seed, an oval or a CSV file, is rebuilt the same)."""
    kwargs = {"seed": seed} if seed is not None and "seed" in track_cfg else {}
    return instantiate(track_cfg, **kwargs)


def time_limit_value(value) -> float | str:
    """env.time_limit as EpisodeRules takes it: seconds, or "auto" (from the track)."""
    if value == AUTO:
        return AUTO
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError(f"env.time_limit must be seconds or 'auto', got {value!r}") from None


def build_env(cfg: DictConfig, render_mode: str | None = None) -> RaceEnv:
    """The single-car env of the config: a RaceEnv, or with race.opponents car 0 of a race
    against them (f1exp.envs.opponents)."""
    race = cfg.get("race")
    if race is not None and race.get("opponents"):
        from f1exp.envs.opponents import build_opponents_env

        return build_opponents_env(cfg, render_mode)
    kwargs = race_env_kwargs(cfg, render_mode)
    sim_factory = kwargs.pop("sim_factory")
    return RaceEnv(sim_factory=lambda t: sim_factory(track=t), **kwargs)


def race_env_kwargs(cfg: DictConfig, render_mode: str | None = None, track=None) -> dict:
    """RaceEnv's arguments from the config (`track`: already built, else from cfg.track), with
    `sim_factory` the sim partial (vehicle and lidar bound, track= to come): build_env's, and
    each car's of the multi-car env (f1exp.envs.multi_car)."""
    env_cfg = cfg.env
    contract = ObservationContract.from_env(env_cfg)
    lidar = build_lidar(env_cfg)
    vehicle = instantiate(cfg.vehicle)
    track = build_track(cfg.track) if track is None else track
    sim_factory = partial(instantiate(cfg.sim), vehicle=vehicle, lidar=lidar)
    terms = {name: instantiate(term) for name, term in cfg.reward.terms.items()}
    rules = EpisodeRules(
        start_mode=str(env_cfg.start.mode),
        start_s=float(env_cfg.start.s),
        start_lateral=float(env_cfg.start.lateral),
        start_speed=float(env_cfg.start.speed),
        terminate_on_collision=bool(env_cfg.terminate_on_collision),
        time_limit=time_limit_value(env_cfg.time_limit),
        max_laps=None if env_cfg.max_laps is None else int(env_cfg.max_laps),
        wrong_way_distance=float(env_cfg.wrong_way.distance),
        wrong_way_terminate=bool(env_cfg.wrong_way.terminate),
        max_start_speed=float(vehicle.v_max),
        min_mean_speed=float(env_cfg.min_mean_speed),
    )
    track_factory = None
    if env_cfg.new_track_each_episode:
        track_factory = partial(build_track, cfg.track)
    return dict(
        track=track,
        sim_factory=sim_factory,
        lidar=lidar,
        contract=contract,
        actions=contract_actions(contract),
        reward=Reward(terms),
        rules=rules,
        track_factory=track_factory,
        render_mode=render_mode,
        footprint=vehicle.footprint,
        randomizer=instantiate(cfg.randomize),
        vehicle=vehicle,
        # render()'s frames are the evaluation videos' (eval.video_*)
        frames=FrameDrawer(FrameStyle.from_config(cfg.eval)) if render_mode else None,
    )


def make_env(*overrides: str, render_mode: str | None = None, **choices) -> RaceEnv:
    """The trainer's config, composed, as an env:

        f1exp.make_env("track=oval", "env.lidar.beams=540")
        gymnasium.make("f1exp/Race-v0", track="oval", sim="single_track",
                       overrides=["env.lidar.beams=540"])

    Keyword arguments choose config groups (`track="oval"` is the override `track=oval`);
    `overrides` (gymnasium.make's spelling of the positional ones) adds any other override."""
    from f1exp.config import compose

    extra = choices.pop("overrides", ())
    if isinstance(extra, str):
        raise TypeError(f"overrides must be a list of 'key=value' strings, got {extra!r}")
    groups = [f"{group}={option}" for group, option in choices.items()]
    return build_env(compose([*groups, *overrides, *extra]), render_mode=render_mode)
