"""Why an episode ended, from the env: the last step's info["end_reason"], one situation per
cause, on both local simulators; and the time limit that follows from the track (auto)."""

import math

import numpy as np
import pytest

import f1exp
from f1exp.evaluation.record import episode_record

WHEELBASE = 0.3302  # m, F1TENTH (REFERENCE.md)
SIMS = ("single_track", "mujoco")


def drive(env, info, act, max_steps=5000):
    """Step `act(info)` until the episode ends; (infos, terminated, truncated)."""
    infos = [info]
    for _ in range(max_steps):
        _, _, terminated, truncated, info = env.step(act(info))
        infos.append(info)
        if terminated or truncated:
            return infos, terminated, truncated
    raise AssertionError(f"no end in {max_steps} steps")


def straight(env, speed=2.0):
    return lambda info: env.actions.to_action(0.0, speed)


def follow_centerline(env, lookahead=1.5, speed=3.0):
    def act(info):
        s, _, _ = env.track.project(info["pose"][:2])
        target = env.track.pose_at((s + lookahead) % env.track.length)[:2]
        x, y, yaw = info["pose"]
        dx, dy = target - [x, y]
        local_y = -np.sin(yaw) * dx + np.cos(yaw) * dy
        curvature = 2 * local_y / (dx * dx + dy * dy)
        return env.actions.to_action(np.arctan(WHEELBASE * curvature), speed)

    return act


def oval(sim, *overrides):
    return f1exp.make_env("track=oval", f"sim={sim}", "env.lidar.noise_std=0.0", *overrides)


def start_turned(env, turn):
    """Reset on the centerline at s = 0, turned by `turn` rad from the direction of travel."""
    x, y, yaw = env.track.pose_at(0.0, 0.0)
    return env.reset(seed=0, options={"pose": [x, y, yaw + turn]})


@pytest.mark.parametrize("sim", SIMS)
def test_a_wall_ahead_ends_in_a_collision(sim):
    env = oval(sim)
    _, info = start_turned(env, -math.pi / 2)  # facing the outer wall of the bottom straight
    infos, terminated, _ = drive(env, info, straight(env))
    env.close()
    assert terminated and infos[-1]["end_reason"] == "collision" and infos[-1]["collision"]
    assert all(i["end_reason"] is None for i in infos[:-1])
    assert episode_record(infos).end_reason == "collision"


@pytest.mark.parametrize("sim", SIMS)
def test_driving_backwards_ends_wrong_way(sim):
    env = oval(sim, "env.wrong_way.distance=2.0")
    _, info = start_turned(env, math.pi)  # along the straight, the wrong way
    infos, terminated, _ = drive(env, info, straight(env))
    env.close()
    last = infos[-1]
    assert terminated and last["end_reason"] == "wrong_way" and not last["collision"]
    assert last["total_progress"] * env.track.length == pytest.approx(-2.0, abs=0.2)


@pytest.mark.parametrize("sim", SIMS)
def test_a_short_time_limit_ends_at_the_time_limit(sim):
    env = oval(sim, "env.time_limit=0.4")
    _, info = env.reset(seed=0)
    infos, terminated, truncated = drive(env, info, straight(env, speed=1.0))
    env.close()
    assert truncated and not terminated and infos[-1]["end_reason"] == "time_limit"
    assert infos[-1]["time"] == pytest.approx(0.4) and len(infos) - 1 == 10  # 10 steps of 40 ms


@pytest.mark.parametrize("sim", SIMS)
def test_the_lap_count_reached_ends_with_laps(sim):
    env = oval(sim, "env.max_laps=1", "env.time_limit=120.0")
    _, info = env.reset(seed=0)
    infos, terminated, truncated = drive(env, info, follow_centerline(env))
    env.close()
    assert truncated and not terminated
    assert infos[-1]["end_reason"] == "laps" and infos[-1]["lap"] == 1


def test_auto_time_limit_is_laps_times_length_over_the_minimum_mean_speed():
    env = oval("single_track", "env.time_limit=auto", "env.max_laps=2", "env.min_mean_speed=4.0")
    _, info = env.reset(seed=0)
    assert env.time_limit == pytest.approx(2 * env.track.length / 4.0)
    assert info["time_limit"] == env.time_limit
    env.close()
    with pytest.raises(ValueError, match="env.max_laps"):
        oval("single_track", "env.time_limit=auto", "env.max_laps=null")
    with pytest.raises(ValueError, match="env.min_mean_speed"):
        oval("single_track", "env.time_limit=auto", "env.max_laps=1", "env.min_mean_speed=0")
    with pytest.raises(ValueError, match="env.time_limit"):
        oval("single_track", "env.time_limit=soon")


def test_an_episode_its_caller_cut_short_was_stopped():
    env = oval("single_track")
    _, info = env.reset(seed=0)
    _, _, _, _, step = env.step(straight(env)(info))
    env.close()
    assert episode_record([info, step]).end_reason == "stopped"


@pytest.mark.parametrize("sim", SIMS)
def test_driving_into_the_car_ahead_ends_by_car_contact(sim):
    """race.contact=end (the default): the learner at full speed into a crawling opponent 4 m
    ahead; its record says car_contact, and its summary counts it apart from
    wall collisions."""
    from f1exp.evaluation.record import summarize

    env = oval(sim, "race.opponents=[{agent: pure_pursuit, speed_scale: 0.1}]")
    track = env.learner.track  # on the centerline of the straight, the opponent 4 m ahead
    _, info = env.reset(seed=0, options={"poses": [track.pose_at(2.0), track.pose_at(6.0)]})
    full = env.learner.actions.to_action(0.0, 5.0)  # car 0's RaceEnv (OpponentsEnv.learner)
    infos, terminated, _ = drive(env, info, lambda _: full, max_steps=200)
    env.close()
    assert terminated and infos[-1]["end_reason"] == "car_contact"
    assert not infos[-1]["collision"] and infos[-1]["contacts"][0]["cause"] == "car"
    summary = summarize([episode_record(infos)])
    assert summary["car_contact_rate"] == 1.0 and summary["collision_rate"] == 0.0
