"""sim=single_track against sim=mujoco: one geometry, two dynamics.

LiDAR: the same pose on the same track gives the same scan (noise off) within 1 cm per beam.
Both backends cast against the same ray scene from the same sensor point: measured max error
over 20 random poses 8e-13 m on the oval, 2e-13 m on Spielberg. The single-track backend's
planar caster (sim.lidar_caster=planar, the default of both backends) against mj_multiRay
(sim.lidar_caster=mujoco): 3e-5 m and 9e-5 m (MuJoCo stores mesh vertices in float32).

Trajectories: the same open-loop slalom, steering SLALOM_AMPLITUDE * cos(2 pi t / SLALOM_PERIOD)
at a constant target speed, started at that speed, for 5 s on a 10 m wide straight, differs
because the physics differ. Measured (mujoco 4.0.1, default sim configs; sim=mujoco at 5 ms
and at 2 ms physics steps within 1 cm and 2 cm of these):
    2 m/s: final position error 0.008 m, max lateral deviation 0.025 m
    5 m/s: final position error 0.64 m, max lateral deviation 0.56 m
At 5 m/s (lateral acceleration up to ~7.6 m/s^2, 74 % of mu g) the ST model's tyres give it
understeer (K = (1/C_Sf - 1/C_Sr) / (mu g) = 0.0028 rad per m/s^2) and a slip lag: its weave is
1.43 m peak to peak against 1.82 m for the kinematic bicycle; MuJoCo's Coulomb sphere wheels
stay close to kinematic (1.72 m; 0.13 m from the kinematic path against 0.69 m for ST).
TRAJECTORY_BOUND is those numbers with a margin: a guard on how far the two models may drift
apart, not a claim that they agree.
"""

import math

import numpy as np
import pytest

import f1exp

NO_NOISE = ("env.lidar.noise_std=0.0", "env.terminate_on_collision=false")
WIDE_STRAIGHT = ("track=oval", "track.straight_length=60.0", "track.width=10.0")
SLALOM_AMPLITUDE = 0.1  # rad
SLALOM_PERIOD = 2.0  # s
SECONDS = 5.0
# m: (final position error, max lateral deviation) allowed per target speed (m/s)
TRAJECTORY_BOUND = {2.0: (0.05, 0.06), 5.0: (1.0, 0.8)}


def scans(env, poses):
    return np.array([env.reset(options={"pose": p})[1]["scan"] for p in poses])


def poses_along(track, count, rng):
    s = rng.uniform(0.0, track.length, count)
    half = np.minimum(track.w_left.min(), track.w_right.min())
    lateral = rng.uniform(-0.5, 0.5, count) * half
    poses = np.array([track.pose_at(si, li) for si, li in zip(s, lateral, strict=True)])
    poses[:, 2] += rng.uniform(-0.3, 0.3, count)
    return poses


def scan_error(*track_overrides, sim, caster):
    """Max beam difference of `sim` with `caster` from sim=mujoco's mj_multiRay."""
    envs = [
        f1exp.make_env("sim=mujoco", "sim.lidar_caster=mujoco", *track_overrides, *NO_NOISE),
        f1exp.make_env(f"sim={sim}", f"sim.lidar_caster={caster}", *track_overrides, *NO_NOISE),
    ]
    poses = poses_along(envs[0].track, 20, np.random.default_rng(0))
    a, b = (scans(e, poses) for e in envs)
    for e in envs:
        e.close()
    return np.abs(a - b).max()


CASTERS = [("single_track", "mujoco"), ("single_track", "planar"), ("mujoco", "planar")]


@pytest.mark.parametrize(("sim", "caster"), CASTERS)
def test_same_pose_same_scan_on_the_oval(sim, caster):
    assert scan_error("track=oval", sim=sim, caster=caster) <= 0.01


@pytest.mark.parametrize(("sim", "caster"), CASTERS)
def test_same_pose_same_scan_on_a_real_circuit(real_tracks, sim, caster):
    path = real_tracks / "Spielberg_centerline.csv"
    assert scan_error("track=csv", f"track.path={path}", sim=sim, caster=caster) <= 0.01


def slalom(sim, speed):
    env = f1exp.make_env(f"sim={sim}", *WIDE_STRAIGHT, *NO_NOISE, "env.time_limit=100.0")
    _, info = env.reset(options={"pose": env.track.pose_at(0.0), "speed": speed})
    poses, dt = [info["pose"]], env.sim.control_dt
    for k in range(round(SECONDS / dt)):
        steer = SLALOM_AMPLITUDE * math.cos(2.0 * math.pi * k * dt / SLALOM_PERIOD)
        _, _, _, _, info = env.step(env.actions.to_action(steer, speed))
        assert not info["collision"]
        poses.append(info["pose"])
    env.close()
    return np.array(poses)


def test_slalom_trajectories_stay_within_the_measured_difference():
    for speed, (final_bound, lateral_bound) in TRAJECTORY_BOUND.items():
        mj, st = slalom("mujoco", speed), slalom("single_track", speed)
        gap = st[:, :2] - mj[:, :2]
        lateral = np.abs(-np.sin(mj[:, 2]) * gap[:, 0] + np.cos(mj[:, 2]) * gap[:, 1])
        assert np.hypot(*gap[-1]) <= final_bound, speed
        assert lateral.max() <= lateral_bound, speed
        # both really weave: the gap is well under the sideways motion the steering causes
        assert lateral.max() < 0.5 * min(np.ptp(mj[:, 1]), np.ptp(st[:, 1])), speed
