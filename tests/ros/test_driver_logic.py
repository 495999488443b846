"""DriverNode over an in-memory transport: pipeline, scaling, clamping, bad scans, watchdog."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from f1exp.agents.policy import Policy
from f1exp.envs.actions import ActionScaler
from f1exp.ros.driver import CommandLimits, DriverNode
from f1exp.ros.scan_matching import ScanMatcher
from f1exp.sensors.lidar import LidarSensor, preprocess_scan
from f1exp.sensors.observation import ObservationContract, ObservedScan

LIDAR = LidarSensor(beams=1080, fov=4.7, max_range=30.0, min_range=0.0, noise_std=0.0, offset=0.275)
S_MAX = 0.4189
ACTIONS = ActionScaler(steer_max=S_MAX, v_min=0.5, v_max=5.0)
LIMITS = CommandLimits(-S_MAX, S_MAX, -5.0, 20.0)
SPEED_SCALE = 5.0
CONTRACT = ObservationContract(
    ObservedScan(beams=1080, fov=4.7, max_range=30.0, min_range=0.0, offset=0.275, downsample=10),
    speed_scale=SPEED_SCALE,
    steer_max=S_MAX,
    v_min=0.5,
    v_max=5.0,
)
TIMEOUT = 0.1


class ScriptedPolicy(Policy):
    def __init__(self, action=(0.0, 0.0)):
        self.action = np.asarray(action, dtype=np.float32)
        self.seen: list[dict] = []
        self.resets = 0

    def act(self, obs):
        self.seen.append(obs)
        return self.action

    def reset(self):
        self.resets += 1


class Clock:
    t = 100.0

    def __call__(self):
        return self.t


@pytest.fixture
def rig(memory_transport, settings):
    def make(action=(0.0, 0.0), limits=LIMITS, mode="resample"):
        policy, clock = ScriptedPolicy(action), Clock()
        node = DriverNode(
            memory_transport,
            policy,
            settings,
            contract=CONTRACT,
            actions=ACTIONS,
            limits=limits,
            matcher=ScanMatcher(LIDAR.angles(), mode, 0.005),
            watchdog_timeout=TIMEOUT,
            clock=clock,
        )
        return node, policy, clock

    return make


def scan_msg(t, ranges, angle_min=-2.35, increment=4.7 / 1079, stamp_sec=5):
    m = t.msgs
    return m.LaserScan(
        header=m.Header(stamp=m.Time(sec=stamp_sec, nanosec=250), frame_id="laser"),
        angle_min=angle_min,
        angle_increment=increment,
        ranges=list(np.asarray(ranges, dtype=np.float64)),
    )


def odom_msg(t, speed):
    m = t.msgs
    return m.Odometry(twist=m.TwistWithCovariance(twist=m.Twist(linear=m.Vector3(x=speed))))


def drives(t):
    return [(d.drive.steering_angle, d.drive.speed) for d in t.published.get("/drive", [])]


def test_scan_to_command_pipeline(rig, memory_transport):
    t = memory_transport
    node, policy, _ = rig(action=(0.5, 0.0))
    ranges = np.linspace(1.0, 12.0, 1080)
    t.deliver("/ego_racecar/odom", odom_msg(t, 2.5))
    t.deliver("/scan", scan_msg(t, ranges))
    obs = policy.seen[0]
    np.testing.assert_array_equal(obs["lidar"], preprocess_scan(ranges, 30.0, 10))
    assert obs["speed"][0] == pytest.approx(2.5 / SPEED_SCALE)
    assert obs["steering"][0] == 0.0 and np.all(obs["prev_action"] == 0.0)
    # a0 = 0.5 -> 0.5 x 0.4189 rad; a1 = 0 -> midway between 0.5 and 5.0 m/s.
    assert drives(t) == [pytest.approx((0.20945, 2.75), rel=1e-6)]
    stamp = t.published["/drive"][0].header.stamp
    assert (stamp.sec, stamp.nanosec) == (5, 250)  # answers that scan
    t.deliver("/scan", scan_msg(t, ranges))
    assert policy.seen[1]["steering"][0] == pytest.approx(0.5, rel=1e-6)
    np.testing.assert_array_equal(policy.seen[1]["prev_action"], [0.5, 0.0])


def test_commands_are_clamped_and_never_nan(rig, memory_transport):
    t = memory_transport
    node, policy, _ = rig(action=(7.0, 3.0), limits=CommandLimits(-S_MAX, S_MAX, -5.0, 2.0))
    t.deliver("/scan", scan_msg(t, np.full(1080, 5.0)))
    assert drives(t)[-1] == pytest.approx((S_MAX, 2.0))  # steering limit, max_speed cap
    policy.action = np.array([np.nan, np.nan], dtype=np.float32)
    t.deliver("/scan", scan_msg(t, np.full(1080, 5.0)))
    assert drives(t)[-1] == pytest.approx((0.0, 0.5))  # straight, slowest allowed target
    np.testing.assert_array_equal(policy.seen[-1]["prev_action"], [1.0, 1.0])
    # The next observation's prev_action is the clean action, by the env's own rule.
    t.deliver("/scan", scan_msg(t, np.full(1080, 5.0)))
    np.testing.assert_array_equal(policy.seen[-1]["prev_action"], [0.0, -1.0])


def test_bad_scans_neither_crash_nor_produce_nan(rig, memory_transport):
    t = memory_transport
    node, policy, _ = rig(action=(0.1, 0.2))
    bad = np.full(1080, 4.0)
    bad[::3], bad[1::7], bad[2::11] = np.nan, np.inf, -1.0
    t.deliver("/scan", scan_msg(t, bad))
    lidar = policy.seen[-1]["lidar"]
    assert np.all(np.isfinite(lidar)) and lidar.min() == 0.0  # negative reads as an obstacle
    for n in (1079, 720, 3000, 1):  # wrong lengths are resampled
        t.deliver("/scan", scan_msg(t, np.full(n, np.nan), increment=4.7 / max(n - 1, 1)))
        assert policy.seen[-1]["lidar"].shape == (108,)
        np.testing.assert_array_equal(policy.seen[-1]["lidar"], 1.0)  # NaN = no return
    before = len(drives(t))
    t.deliver("/scan", scan_msg(t, []))  # nothing to resample: refused
    t.deliver("/scan", scan_msg(t, np.full(1080, 3.0), increment=float("nan")))
    assert len(drives(t)) == before
    assert np.all(np.isfinite(drives(t)))


def test_refuse_mode_publishes_nothing_for_mismatched_scans(rig, memory_transport):
    t = memory_transport
    node, policy, _ = rig(mode="refuse")
    t.deliver("/scan", scan_msg(t, np.full(720, 3.0), increment=4.7 / 719))
    assert drives(t) == [] and policy.seen == []


def test_watchdog_stops_the_car(rig, memory_transport):
    t = memory_transport
    node, policy, clock = rig(action=(-0.5, 1.0))
    node.tick()  # before any scan: stop
    assert drives(t) == [(0.0, 0.0)]
    t.deliver("/scan", scan_msg(t, np.full(1080, 5.0)))
    assert drives(t)[-1] == pytest.approx((-0.5 * S_MAX, 5.0))
    clock.t += 0.9 * TIMEOUT
    node.tick()
    assert len(drives(t)) == 2  # fresh enough: nothing added
    clock.t += 0.2 * TIMEOUT
    node.tick()
    node.tick()  # and again every tick while scans stay away
    assert drives(t)[2:] == [pytest.approx((-0.5 * S_MAX, 0.0))] * 2  # speed 0, steering held
    # a refused scan does not feed the watchdog
    node.matcher.mode = "refuse"
    t.deliver("/scan", scan_msg(t, np.full(720, 5.0), increment=4.7 / 719))
    node.tick()
    assert drives(t)[-1][1] == 0.0


def test_reset_topics_forget_the_policy_state(rig, memory_transport):
    t = memory_transport
    node, policy, _ = rig(action=(0.8, 0.0))
    t.deliver("/scan", scan_msg(t, np.full(1080, 5.0)))
    t.deliver("/f1exp/reset", t.msgs.Empty())
    t.deliver("/scan", scan_msg(t, np.full(1080, 5.0)))
    assert policy.resets == 1
    assert policy.seen[-1]["steering"][0] == 0.0 and np.all(policy.seen[-1]["prev_action"] == 0)
    t.deliver("/initialpose", t.msgs.PoseWithCovarianceStamped())
    assert policy.resets == 2


# ----- fuzzing the LaserScan decoding (hypothesis; 1,000 cases: uv run pytest -m slow) -------
# Any beam count, angles and ranges give a finite command or a refused scan (the watchdog then
# stops the car): never an exception, never a non-finite observation.

ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True, width=32)
CASES = [200, pytest.param(1000, marks=pytest.mark.slow)]
SCANS = st.tuples(
    st.one_of(st.just(1080), st.integers(0, 1500)),
    st.one_of(st.just(-2.35), ANY_FLOAT),
    st.one_of(st.just(4.7 / 1079), st.floats(-0.1, 0.1), ANY_FLOAT),
    st.lists(ANY_FLOAT, min_size=1, max_size=8),
)


@pytest.mark.parametrize("examples", CASES)
def test_any_laserscan_gives_a_finite_command_or_none(rig, memory_transport, examples):
    t = memory_transport
    m = t.msgs
    node, policy, _ = rig(action=(0.3, 0.2))

    health = [HealthCheck.too_slow, HealthCheck.function_scoped_fixture]

    @settings(max_examples=examples, deadline=None, database=None, derandomize=True,
              suppress_health_check=health)  # fmt: skip
    @given(SCANS)
    def check(case):
        n, angle_min, increment, values = case
        before_obs, before_drives = len(policy.seen), len(t.published.get("/drive", []))
        msg = m.LaserScan(
            header=m.Header(stamp=m.Time(sec=1, nanosec=0), frame_id="laser"),
            angle_min=angle_min,
            angle_increment=increment,
            ranges=list(np.resize(np.array(values, dtype=np.float64), n)),
        )
        t.deliver("/scan", msg)
        published = t.published.get("/drive", [])[before_drives:]
        if len(policy.seen) == before_obs:  # refused
            assert not published
            return
        obs = policy.seen[-1]
        assert all(np.isfinite(v).all() for v in obs.values())
        assert 0.0 <= obs["lidar"].min() and obs["lidar"].max() <= 1.0
        assert len(published) == 1
        drive = published[0].drive
        assert math.isfinite(drive.steering_angle) and math.isfinite(drive.speed)

    check()


def test_driver_priority_is_set_or_refused_naming_the_key():
    import os
    import subprocess
    import sys

    from f1exp.ros.drive import set_priority

    for bad in ("high", 25, 1.5):
        with pytest.raises(ValueError, match="ros.driver.nice"):
            set_priority(bad)
    # In a child: a lower priority (higher nice) needs no privilege and is what the OS reports.
    target = min(os.getpriority(os.PRIO_PROCESS, 0) + 2, 19)
    code = f"import os; from f1exp.ros.drive import set_priority; set_priority({target}); "
    code += "print(os.getpriority(os.PRIO_PROCESS, 0))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == str(target)
