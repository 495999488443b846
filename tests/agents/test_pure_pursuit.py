"""Pure pursuit: the bicycle geometry of its steering against hand-computed values and an
analytic circle, its lookahead and speed, the pose contract, and a clean lap in the env."""

from __future__ import annotations

import math

import numpy as np
import pytest

from f1exp.agents.build import build_policy
from f1exp.agents.policy import with_pose
from f1exp.agents.pure_pursuit import pursuit_steer
from f1exp.config import compose
from f1exp.sensors.observation import ObservationContract

L = 0.33


@pytest.mark.parametrize("alpha", [-0.9, -0.3, 0.0, 0.2, 0.7])
@pytest.mark.parametrize("ld", [0.5, 1.2, 3.0])
def test_steer_for_a_known_lookahead_point(alpha, ld):
    # A car at (1, 2) heading 0.4 rad; the point ld away at alpha from its heading.
    pose = np.array([1.0, 2.0, 0.4])
    target = pose[:2] + ld * np.array([math.cos(0.4 + alpha), math.sin(0.4 + alpha)])
    assert pursuit_steer(pose, target, L) == pytest.approx(math.atan(2 * L * math.sin(alpha) / ld))


@pytest.mark.parametrize("radius", [2.0, 5.0, 20.0])
@pytest.mark.parametrize("ld", [0.4, 1.0, 2.5])
def test_on_a_circle_it_steers_the_circle(radius, ld):
    """On a circle, tangent to it, with the target on it a chord ld ahead: the arc through both
    is the circle itself, so steer = atan(L / R) whatever ld (Ackermann geometry)."""
    phi = 2 * math.asin(ld / (2 * radius))  # the chord ld spans this angle of the circle
    pose = np.array([radius, 0.0, math.pi / 2])  # counter-clockwise, centre at the origin
    target = radius * np.array([math.cos(phi), math.sin(phi)])
    assert pursuit_steer(pose, target, L) == pytest.approx(math.atan(L / radius), rel=1e-9)
    mirrored = np.array([radius, 0.0, -math.pi / 2]), target * [1, -1]
    assert pursuit_steer(*mirrored, L) == pytest.approx(-math.atan(L / radius), rel=1e-9)


def circle_policy(*overrides, radius=10.0):
    cfg = compose(
        [
            "agent=pure_pursuit",
            "track=oval",
            "track.straight_length=0",
            f"track.radius={radius}",
            "env.action.v_max=8.0",
            *overrides,
        ]
    )
    space = ObservationContract.from_env(cfg.env).observation_space()
    return cfg, build_policy(cfg, space), space


def obs_at(space, speed, steering=0.0, speed_scale=5.0):
    obs = {k: np.zeros(s.shape, np.float32) for k, s in space.spaces.items()}
    obs["speed"][0], obs["steering"][0] = speed / speed_scale, steering
    return obs


def test_policy_on_an_analytic_circle():
    """track=oval with straight 0 is a circle of radius 10 with no raceline: the centerline's
    speed from curvature is sqrt(a_lat R) (capped), and on the circle the steering is the
    circle's, atan(L / R), plus the understeer term K v^2 / R."""
    cfg, policy, space = circle_policy("agent.policy.latency=0.0")
    p = cfg.agent.policy
    wheelbase = p.lf + p.lr
    v_expect = min(math.sqrt(p.centerline.lateral_acceleration * 10.0), p.centerline.top_speed)
    for speed in (0.0, 3.0, 6.0):
        policy.reset()
        pose = [0.0, -10.0, 0.0]  # on the circle, tangent, counter-clockwise
        steer, target = policy.actions.to_command(
            policy.act(with_pose(policy, obs_at(space, speed), pose))
        )
        want = math.atan(wheelbase / 10.0) + p.understeer_gradient * speed**2 / 10.0
        # The centerline is a 0.25 m polygon, smoothed: its chords lie within ~1 mm of the circle.
        assert steer == pytest.approx(want, abs=0.003)
        assert target == pytest.approx(v_expect, rel=0.01)


def test_lookahead_grows_with_speed_and_distance_from_the_line():
    cfg, policy, space = circle_policy()
    p = cfg.agent.policy
    for speed, offset in ((0.0, 0.0), (5.0, 0.0), (20.0, 0.0), (0.0, 0.5)):
        pose = np.array([0.0, -10.0 + offset, 0.0])
        near = policy.nearest(pose[:2])
        ld = min(max(p.lookahead_min + p.lookahead_gain * speed, p.lookahead_min), p.lookahead_max)
        ld += p.lookahead_offset_gain * policy.offset(pose[:2], near)
        target = policy.target(pose[:2], near, ld)
        assert math.dist(pose[:2], target) == pytest.approx(ld, abs=1e-9)
        assert target[0] > 0  # ahead, counter-clockwise


def test_off_the_line_it_slows_until_joined():
    cfg, policy, space = circle_policy()
    p = cfg.agent.policy
    off = with_pose(policy, obs_at(space, 2.0), [0.0, -10.6, 0.0])  # 0.6 m outside the line
    assert policy.actions.to_command(policy.act(off))[1] == pytest.approx(p.rejoin_speed)
    on = with_pose(policy, obs_at(space, 2.0), [0.0, -10.0, 0.0])
    assert policy.actions.to_command(policy.act(on))[1] > p.rejoin_speed + 1.0


def test_the_pose_is_required():
    _, policy, space = circle_policy()
    assert policy.uses_pose
    with pytest.raises(ValueError, match="pose"):
        policy.act(obs_at(space, 1.0))
    with pytest.raises(ValueError, match="pose"):
        with_pose(policy, obs_at(space, 1.0), None)


def test_a_clean_lap_in_the_env():
    """f1exp-eval's harness gives it the pose: a lap of the oval, clean, about as fast as the
    centerline speed profile allows (sqrt(a_lat R) in the bends, top speed on the straights)."""
    from f1exp.evaluation import evaluation_config, run_episodes

    cfg = compose(
        ["agent=pure_pursuit", "track=oval", "track.straight_length=5", "sim=single_track"]
        + ["env.action.v_max=8.0", "env.lidar.beams=108", "env.lidar.downsample=1"]
        + ["eval.episodes=1", "eval.laps=1", "eval.render_png=false"]
    )
    track, (episode,) = run_episodes(evaluation_config(cfg))
    assert episode.laps == 1 and not episode.collision
    from f1exp.tracks import Raceline

    c = cfg.agent.policy.centerline
    ideal = Raceline.from_path(track.centerline, **c).lap_time
    assert ideal < episode.lap_times[0] < 1.3 * ideal
