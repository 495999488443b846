"""sim=mujoco's control step sets the knuckles' targets only when the bicycle angle moves, and
reads MjData through views kept from construction: the same simulation, bit for bit, as the
loop that set them at every physics step through fresh views."""

import math

import mujoco
import numpy as np
from hydra.utils import instantiate

from f1exp.config import group_option
from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.mujoco_car import ackermann

LIDAR = LidarSensor(5, 4.7, 30.0, min_range=0.0, noise_std=0.0, offset=0.275)


def backend(track, vehicle):
    return instantiate(group_option("sim", "mujoco"))(track=track, vehicle=vehicle, lidar=LIDAR)


def interpreted_step(sim, steer, speed):
    """MujocoBackend.step as it was: ackermann and both knuckle targets at every physics step."""
    veh, d = sim.vehicle, sim.data
    target = min(max(float(steer), veh.s_min), veh.s_max)
    d.ctrl[sim._drive] = min(max(float(speed), veh.v_min), veh.v_max)
    sim._limit_drive_force(sim._speed())
    left, right = sim._steer_act
    down, up = veh.sv_min * sim.timestep, veh.sv_max * sim.timestep
    cmd, touched = sim._steer_cmd, 0.0
    for i in range(sim.substeps):
        cmd += min(max(target - cmd, down), up)
        d.ctrl[left], d.ctrl[right] = ackermann(cmd, veh.wheelbase, sim.car.track_width)
        mujoco.mj_step2(sim.model, d)
        if i:
            touched += d.sensordata[sim._contact_sensor]
        mujoco.mj_step1(sim.model, d)
    sim._steer_cmd = cmd
    sim._collision = touched > 0 or sim._touching_wall()
    return sim.state


def test_step_equals_the_loop_that_set_every_target():
    vehicle = instantiate(group_option("vehicle", "f1tenth"))
    track = instantiate(group_option("track", "oval"))
    ours, theirs = backend(track, vehicle), backend(track, vehicle)
    rng = np.random.default_rng(0)
    start = track.pose_at(0.0)
    steer, collisions = 0.0, 0
    for i in range(600):
        if i % 20 == 0:
            steer = rng.uniform(-0.45, 0.45)  # beyond the limit too: clipped
        speed = rng.uniform(0.0, 5.0)
        got, want = ours.step(steer, speed), interpreted_step(theirs, steer, speed)
        assert got == want and ours.collision == theirs.collision, i
        np.testing.assert_array_equal(ours.data.qpos, theirs.data.qpos)
        np.testing.assert_array_equal(ours.data.ctrl, theirs.data.ctrl)
        if ours.collision:
            collisions += 1
            ours.reset(start), theirs.reset(start)
    assert collisions > 0  # the comparison covered wall contacts too
    assert math.isfinite(ours.state.speed)
