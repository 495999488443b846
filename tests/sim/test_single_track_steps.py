"""The compiled physics loop of sim=single_track (f1exp.sim.single_track_steps, with the contact
prefilter) against the interpreted loop it replaced: the same states, bit for bit, and the same
contacts, for both steering controllers, with and without the steering delay."""

import math
from collections import deque

import numpy as np
import pytest
from hydra.utils import instantiate
from omegaconf import OmegaConf

from f1exp.config import group_option
from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.controllers import SpeedController, SteeringController, SteeringDelay
from f1exp.sim.scene import WallScene

VEHICLE = instantiate(group_option("vehicle", "f1tenth"))
LIDAR = LidarSensor(beams=3, fov=math.pi, max_range=30.0, min_range=0.0, noise_std=0.0,
                    offset=0.275)  # fmt: skip
TWO_PI = 2.0 * math.pi


def steer_rate(c, target, delta):
    """SteeringController before its maths were compiled."""
    error = target - delta
    if c.mode == "bang_bang":
        if abs(error) <= c.tolerance:
            return 0.0
        return c.sv_max if error > 0.0 else c.sv_min
    return min(max(error / c.dt, c.sv_min), c.sv_max)


def accel(c, target, v):
    """SpeedController before its maths were compiled."""
    error = target - v
    factor = c.forward if v > 0.0 else c.reverse
    scale = c.v_max if error > 0.0 else -c.v_min
    return factor * c.a_max / scale * error


class Interpreted:
    """SingleTrackBackend.step's loop as it was: Python calls per physics step, MuJoCo's contact
    test at every one (a WallScene without the prefilter)."""

    def __init__(self, sim, track):
        self.sim = sim
        self.scene = WallScene([track.left_wall, track.right_wall], sim.scene.rays.spec,
                               VEHICLE.footprint)  # fmt: skip
        self.queue = deque([0.0] * sim.delay.steps)

    def step(self, s, steer, speed):
        sim, lr = self.sim, self.sim._lr
        collision = False
        for _ in range(sim._substeps):
            target = steer
            if sim.delay.steps:
                self.queue.append(steer)
                target = self.queue.popleft()
            sv = steer_rate(sim.steer_control, target, s[2])
            a = accel(sim.speed_control, speed, s[3])
            s = sim.model.rk4(s, sv, a, sim.dt)
            yaw = s[4]
            if self.scene.footprint_collides(
                (s[0] - lr * math.cos(yaw), s[1] - lr * math.sin(yaw), yaw)
            ):
                beta, _ = sim.model.kinematic_slip_and_yaw_rate(s[2], 0.0)
                s = (s[0], s[1], s[2], 0.0, yaw, 0.0, beta)
                collision = True
                break
        return s[:4] + ((s[4] + math.pi) % TWO_PI - math.pi,) + s[5:], collision

    def reset(self):
        self.queue = deque([0.0] * self.sim.delay.steps)


@pytest.mark.parametrize(
    ("controller", "delay"), [("deadbeat", 2), ("bang_bang", 2), ("deadbeat", 0)]
)
def test_compiled_loop_equals_the_interpreted_one(controller, delay):
    track = instantiate(group_option("track", "oval"))
    cfg = OmegaConf.merge(
        group_option("sim", "single_track"),
        {"steering": {"controller": controller}, "steer_delay_steps": delay},
    )
    sim = instantiate(cfg)(track=track, vehicle=VEHICLE, lidar=LIDAR)
    ref = Interpreted(sim, track)
    rng = np.random.default_rng(0)
    start = track.pose_at(0.0)
    sim.reset(start)
    s, contacts, steer = sim._s, 0, 0.0
    for i in range(3000):
        if i % 25 == 0:  # a new wander: some end at a wall
            steer = rng.uniform(-0.42, 0.42)
        speed = rng.uniform(-1.0, 6.0)
        want, collided = ref.step(s, steer, speed)
        sim.step(steer, speed)
        assert sim._s == want and sim.collision == collided, i
        s = want
        if collided:
            contacts += 1
            sim.reset(start)
            ref.reset()
            s = sim._s
    assert contacts >= 5  # the comparison covered contacts too


def test_steering_delay_ring_is_a_fifo_of_zeros_after_reset():
    delay = SteeringDelay(2)
    assert [delay(v) for v in (1.0, 2.0, 3.0, 4.0)] == [0.0, 0.0, 1.0, 2.0]
    delay.reset()
    assert [delay(v) for v in (5.0, 6.0, 7.0)] == [0.0, 0.0, 5.0]
    assert SteeringDelay(0)(0.3) == 0.3


@pytest.mark.parametrize("mode", ["deadbeat", "bang_bang"])
def test_controllers_compute_what_they_did_interpreted(mode):
    steering = SteeringController(-3.2, 3.2, 0.01, mode=mode, tolerance=1e-4)
    speed = SpeedController(9.51, -5.0, 20.0, forward=10.0, reverse=2.0)
    rng = np.random.default_rng(4)
    for target, now in rng.uniform(-1.0, 1.0, (500, 2)):
        assert steering(target, now) == steer_rate(steering, target, now)
        assert speed(8 * target, 8 * now) == accel(speed, 8 * target, 8 * now)
    assert steering(0.1, 0.1 + 5e-5) == steer_rate(steering, 0.1, 0.1 + 5e-5)  # the dead band
