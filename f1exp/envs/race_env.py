"""RaceEnv: one car on one track, driven from LiDAR, as a Gymnasium environment."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

from f1exp.envs.actions import ActionScaler
from f1exp.envs.inputs import check_on_road, check_reset_options
from f1exp.envs.laps import LapCounter
from f1exp.envs.rewards import Reward, StepContext
from f1exp.sensors.lidar import LidarSensor
from f1exp.sensors.observation import ObservationContract
from f1exp.sim.base import CarState, SimBackend
from f1exp.sim.frames import FrameDrawer, lap_lines
from f1exp.sim.randomize import (
    ActionDelay,
    DomainRandomizer,
    changes_vehicle,
    randomized_lidar,
    randomized_vehicle,
)
from f1exp.sim.scene import Footprint

# Why an episode ended: info["end_reason"] of its last step (None before). `car_contact`: the
# multi-car env's race.contact=end rule ended it (the car caused a car-car contact). `stopped` is
# left for the callers: an episode they cut short themselves, which the env never ended.
END_REASONS = ("laps", "collision", "wrong_way", "time_limit", "car_contact", "stopped")
AUTO = "auto"  # env.time_limit: from the track, max_laps x length / env.min_mean_speed


@dataclass(frozen=True)
class EpisodeRules:
    """Start rule and episode ends (conf/env/default.yaml)."""

    start_mode: str  # "fixed" or "random"
    start_s: float
    start_lateral: float
    start_speed: float
    terminate_on_collision: bool
    time_limit: float | str  # s, or AUTO
    max_laps: int | None
    wrong_way_distance: float
    wrong_way_terminate: bool
    max_start_speed: float = math.inf  # m/s a reset may ask for: the vehicle's top speed
    min_mean_speed: float | None = None  # m/s: the slowest pace time_limit=auto waits for

    def __post_init__(self) -> None:
        if self.start_mode not in ("fixed", "random"):
            raise ValueError(f"env.start.mode must be 'fixed' or 'random', got {self.start_mode!r}")
        if self.max_laps is not None and self.max_laps < 1:
            raise ValueError(f"env.max_laps must be >= 1 or null, got {self.max_laps}")
        if self.time_limit == AUTO:
            if self.max_laps is None:
                raise ValueError("env.time_limit=auto needs env.max_laps (the laps it times)")
            if self.min_mean_speed is None or not self.min_mean_speed > 0:
                raise ValueError(
                    f"env.time_limit=auto needs env.min_mean_speed > 0 m/s, got "
                    f"{self.min_mean_speed}"
                )
        elif isinstance(self.time_limit, str) or not self.time_limit > 0:
            raise ValueError(f"env.time_limit must be > 0 s or 'auto', got {self.time_limit!r}")

    def time_limit_for(self, track_length: float) -> float:
        """The episode's time limit on a track of this length, s."""
        if self.time_limit == AUTO:
            return self.max_laps * track_length / self.min_mean_speed
        return float(self.time_limit)

    def end_reason(
        self, collision: bool, wrong_way: bool, laps: int, t: float, time_limit: float
    ) -> str | None:
        """Why the episode ends at this step (None: it goes on). A crash or a wrong turn
        outranks the lap count and the clock: that step's lap, if any, ended in it."""
        if collision and self.terminate_on_collision:
            return "collision"
        if wrong_way and self.wrong_way_terminate:
            return "wrong_way"
        if self.max_laps is not None and laps >= self.max_laps:
            return "laps"
        if t >= time_limit - 1e-9:
            return "time_limit"
        return None


class RaceEnv(gym.Env):
    """One F1TENTH car racing laps of one closed track, driven from its LiDAR.

    Build it from the config (`f1exp.make_env(*overrides)`, or `gymnasium.make("f1exp/Race-v0",
    track="oval", sim="single_track", overrides=["env.lidar.beams=540"])`).

    Action space: `Box(-1, 1, (2,), float32)` = (steering, speed). Steering angle = a0 x
    env.action.steer_max; target speed = a1 mapped linearly from [-1, 1] onto [env.action.v_min,
    env.action.v_max]. Out-of-range components are clipped before anything sees them (simulator,
    every reward term, the next observation). A non-finite component is replaced, steering by 0
    (straight ahead) and speed by the allowed speed closest to standstill, and counted in
    info["nonfinite_actions"]: rewards and observations stay finite. An action of another shape
    than (2,) is a ValueError.

    Observation space: Dict of float32 vectors, built by the observation contract
    (`contract`, f1exp.sensors.observation): `lidar` (the scan min-pooled to env.lidar.beams /
    env.lidar.downsample beams, range / max_range in [0, 1]), `speed` (m/s / env.speed_scale),
    `steering` (angle / steer_max), `prev_action` (2,).

    Rewards: the weighted sum of the reward group's terms (conf/reward/), each term's weighted
    value in info["reward_terms"].

    Starting state: without options, base_link on the track at env.start.s (or uniformly random
    along it, env.start.mode=random) and env.start.lateral, facing along the centerline, at
    env.start.speed. Reset options (others are a ValueError, and the env stays usable):
    `pose` [x, y, yaw] (finite, on the road: the car is placed exactly there) and `speed` (m/s,
    from 0 to vehicle.v_max).

    Episode end: terminated on a collision (env.terminate_on_collision) or on driving
    env.wrong_way.distance backwards (env.wrong_way.terminate); truncated at env.time_limit
    seconds or after env.max_laps laps. env.time_limit=auto: max_laps x the track's length /
    env.min_mean_speed (per track: a new track each episode gets its own). The last step's
    info["end_reason"] says which (END_REASONS: collision, wrong_way, laps, time_limit).

    Info (after reset and every step): pose [x, y, yaw] of base_link, speed (m/s along the
    heading), scan (the full simulated scan in metres, noise included, clipped to the range),
    progress (fraction of the current lap), total_progress (laps driven, fractional), lap
    (completed laps), lap_times (s), collision, wrong_way, time (s), nonfinite_actions (action
    components replaced this episode), domain (this episode's randomised parameters); after a
    step also reward_terms.

    Domain randomisation (`randomizer`, conf/randomize/): at every reset the episode's car
    physics (given to the simulator as a changed `vehicle`), LiDAR noise and dropout, and a
    latency of k control steps in the action path (the simulator receives the command of k
    steps ago; before that, ActionScaler.idle_action's) are drawn from the env's generator;
    info["domain"] holds the draw ({} without randomisation).

    Arguments: `sim_factory(track)` builds the backend for a track; `track_factory(seed)` is
    given when the track changes every episode (env.new_track_each_episode); `footprint` is the
    car's body, drawn by `render()` (in `frames`' view and size); `vehicle` is the nominal car
    the randomizer perturbs.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(
        self,
        track,
        sim_factory: Callable[[Any], SimBackend],
        lidar: LidarSensor,
        contract: ObservationContract,
        actions: ActionScaler,
        reward: Reward,
        rules: EpisodeRules,
        track_factory: Callable[[int], Any] | None = None,
        render_mode: str | None = None,
        footprint: Footprint | None = None,
        randomizer: DomainRandomizer | None = None,
        vehicle=None,
        frames: FrameDrawer | None = None,
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.footprint = footprint  # the car's body, drawn by render()
        self.frames = frames or FrameDrawer()  # render()'s view, size and text (eval.video_*)
        self.sim_factory = sim_factory
        self.track_factory = track_factory
        if lidar.beams != contract.scan.beams:  # the sensor must cast what the contract pools
            raise ValueError(
                f"the LiDAR casts {lidar.beams} beams, the observation contract expects "
                f"env.lidar.beams={contract.scan.beams}"
            )
        self.lidar = lidar
        self.contract = contract
        self.actions = actions
        self.reward = reward
        self.rules = rules
        self.randomizer = randomizer
        self.vehicle = vehicle
        self.domain: dict = {}
        self.sensor = lidar  # this episode's LiDAR (randomised noise and dropout)
        self.delay = ActionDelay(0, (0.0, 0.0))
        self.observation_space = contract.observation_space()
        self.action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.nonfinite_actions = 0
        self._use_track(track)
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self.sim.control_dt)}

    def _use_track(self, track) -> None:
        if getattr(self, "sim", None) is not None:
            self.sim.close()
        self.track = track
        self.sim = self.sim_factory(track)
        self.laps = LapCounter(track.length, self.rules.wrong_way_distance)
        self.time_limit = self.rules.time_limit_for(track.length)

    # -- gymnasium API -------------------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        pose, speed = self._start(seed, options)
        return self._started(self.sim.reset(pose, speed=speed))

    def step(self, action):
        action, (steer, speed) = self._command(action)
        return self._stepped(self.sim.step(steer, speed), action)

    # -- reset and step around the simulator's (the multi-car env steps all cars at once) -----

    def _start(self, seed: int | None, options: dict | None) -> tuple[np.ndarray, float]:
        """A reset up to the simulator's: the episode's seed, track and domain; (pose, speed)."""
        pose, speed = check_reset_options(
            options, self.rules.start_speed, self.rules.max_start_speed
        )
        super().reset(seed=seed)
        if self.track_factory is not None:
            self._use_track(self.track_factory(int(self.np_random.integers(2**31))))
        self._randomize()
        if pose is not None:
            check_on_road(pose, self.track)
        else:
            s0 = self.rules.start_s
            if self.rules.start_mode == "random":
                s0 = float(self.np_random.uniform(0.0, self.track.length))
            pose = self.track.pose_at(s0, self.rules.start_lateral)
        return pose, speed

    def _started(self, state: CarState):
        """The rest of a reset, the car placed at `state`: (observation, info)."""
        self.nonfinite_actions = 0
        self.t = 0.0
        self.steps = 0
        self.prev_action = np.zeros(2, dtype=np.float32)
        s, _, _ = self.track.project(state.pose[:2])
        self.laps.reset(float(s), self.t)
        self.trajectory = [(state.x, state.y)]  # base_link positions, one per reset and step
        scan = self.sensor.measure(self.sim.scan(), self.np_random)
        self._last_scan = scan
        return self._observe(state, scan), self._info(state, scan, collision=False)

    def _command(self, action) -> tuple[np.ndarray, tuple[float, float]]:
        """(the cleaned action, the (steer, speed) targets the simulator gets now)."""
        a0, a1, replaced = self.actions.clean(action)
        self.nonfinite_actions += replaced
        return np.array([a0, a1], dtype=np.float32), self.delay(self.actions.command(a0, a1))

    def _stepped(self, state: CarState, action: np.ndarray, scan=None, lidar=None):
        """The rest of a step, the simulator having moved the car to `state`. `scan`, `lidar`:
        this car's measured scan and its pooled observation, where the caller made them (the
        multi-car env, for all cars in one call: f1exp.sensors.lidar.measure_and_pool)."""
        dt = self.sim.control_dt
        self.t += dt
        self.steps += 1
        if scan is None:
            scan = self.sensor.measure(self.sim.scan(), self.np_random)
        self._last_scan = scan
        self.trajectory.append((state.x, state.y))

        # The last step's s as hint: a local search, and the car stays on its own stretch of road
        # where two stretches come close. Plain floats in and out.
        s, lateral, heading = self.track.project_point(state.x, state.y, self.laps.s)
        delta = self.laps.update(s, self.t)
        collision = bool(self.sim.collision)
        ctx = StepContext(
            delta_progress=delta,
            track_length=self.track.length,
            dt=dt,
            speed=state.speed,
            heading_error=(state.yaw - heading + math.pi) % (2 * math.pi) - math.pi,
            lateral=lateral,
            half_width=self._half_width(s, lateral),
            collision=collision,
            action=action,
            prev_action=self.prev_action,
        )
        reward, parts = self.reward(ctx)
        self.prev_action = action

        reason = self.rules.end_reason(
            collision, self.laps.wrong_way, self.laps.laps, self.t, self.time_limit
        )
        terminated = reason in ("collision", "wrong_way")
        truncated = reason in ("laps", "time_limit")
        info = self._info(state, scan, collision)
        info["end_reason"] = reason
        info["reward_terms"] = parts
        return self._observe(state, scan, lidar), reward, terminated, truncated, info

    def render(self, others=()):
        """rgb_array: the frame of evaluation videos (f1exp.sim.frames), (H, W, 3) uint8;
        `others`: (pose, colour) of the other cars on the track (OpponentsEnv's)."""
        if self.render_mode != "rgb_array":
            return None
        if self.footprint is None:
            raise ValueError("render() needs the car's footprint (vehicle.footprint)")
        laps, speed = self.laps, self.sim.state.speed
        text = lap_lines(laps.laps, laps.lap_times, self.t, speed, self.rules.max_laps)
        return self.frames.frame(
            self.track,
            self.sim.state.pose,
            self.footprint,
            self.trajectory,
            scan=self._last_scan,
            lidar=self.lidar,
            lines=text,
            others=others,
        )

    def close(self) -> None:
        self.sim.close()

    # -- helpers -------------------------------------------------------------------------------

    def _randomize(self) -> None:
        """Draw this episode's domain and apply it (the simulator was just reset or built)."""
        self.domain = {} if self.randomizer is None else self.randomizer.sample(self.np_random)
        if changes_vehicle(self.domain):
            if self.vehicle is None:
                raise ValueError("randomising the car's physics needs the env's nominal vehicle")
            self.sim.set_vehicle(randomized_vehicle(self.vehicle, self.domain))
        self.sensor = randomized_lidar(self.lidar, self.domain)
        idle = self.actions.command(*self.actions.idle_action())
        self.delay = ActionDelay(int(self.domain.get("latency_steps", 0)), idle)

    def _half_width(self, s: float, lateral: float) -> float:
        left, right = self.track.lateral_limits(s)
        return float(left if lateral >= 0 else right)

    def _observe(self, state: CarState, scan: np.ndarray, lidar=None) -> dict[str, np.ndarray]:
        return self.contract.observe(scan, state.speed, state.steer, self.prev_action, lidar)

    def _info(self, state: CarState, scan: np.ndarray, collision: bool) -> dict[str, Any]:
        total = self.laps.progress
        return {
            "pose": state.pose,
            "speed": float(state.speed),
            "scan": scan,
            "progress": float(total % 1.0),
            "total_progress": float(total),
            "lap": self.laps.laps,
            "lap_times": list(self.laps.lap_times),
            "collision": collision,
            "wrong_way": self.laps.wrong_way,
            "time": self.t,
            "time_limit": self.time_limit,
            "end_reason": None,
            "nonfinite_actions": self.nonfinite_actions,
            "domain": dict(self.domain),
        }
