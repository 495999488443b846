"""End to end over loopback DDS: f1exp-sim-bridge and the driver node (or sim=ros) as processes.

Over Cyclone DDS alone, over the real ROS 2 stack alone (rclpy on Fast DDS), and across the
two vendors: the car's side on ROS 2 (rclpy), f1exp's on Cyclone DDS, or the other way round.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys

import numpy as np
import pytest

pytestmark = pytest.mark.integration  # node processes talking over DDS

SIM = ["track=oval", "sim=single_track"]
FTG = ["agent=ftg"]  # laps the oval in the env: 1.22-1.23 laps in 25 s over 8 seeds
RATE = 2.0  # sim seconds per wall second: 25 s of driving in 12.5 s
DRIVE_S = 25.0
STARTUP_S = 60.0  # imports, scene build and DDS discovery on a busy 2-core machine


def launch(module, env, transport, *overrides):
    cmd = [sys.executable, "-m", module, *SIM, f"ros.transport={transport}", *overrides]
    return subprocess.Popen(
        cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )


def stop(proc) -> str:
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    out = proc.communicate(timeout=30)[0]
    print(out)
    return out


def need_rclpy(request, *transports):
    if "rclpy" in transports:
        request.getfixturevalue("rclpy_transport_ready")


# (bridge, driver): the cross-vendor pair is a simulator on Cyclone DDS driven by ROS 2's rclpy.
@pytest.mark.parametrize(
    "bridge_t, driver_t",
    [("dds", "dds"), ("rclpy", "rclpy"), ("dds", "rclpy")],
    ids=["dds", "rclpy", "cross_vendor"],
)
def test_driver_node_laps_the_oval_on_the_bridge(
    request, bridge_t, driver_t, dds_env, dds_peer, tmp_path
):
    need_rclpy(request, bridge_t, driver_t)
    driver = launch(
        "f1exp.ros.drive", dds_env, driver_t, *FTG, f"hydra.run.dir={tmp_path / 'drive'}"
    )
    bridge = None
    try:
        # The node is up once it publishes its stop commands (no scan yet).
        dds_peer.wait_for(lambda: dds_peer.drives or driver.poll() is not None, STARTUP_S, "node")
        assert driver.poll() is None
        bridge = launch(
            "f1exp.ros.bridge",
            dds_env,
            bridge_t,
            f"ros.bridge.rate={RATE}",
            f"ros.bridge.duration={DRIVE_S}",
            f"hydra.run.dir={tmp_path / 'bridge'}",
        )
        bridge.wait(timeout=STARTUP_S + DRIVE_S / RATE)
        assert bridge.returncode == 0, stop(bridge)
    finally:
        stop(driver)
        if bridge is not None:
            stop(bridge)
    summary = json.loads((tmp_path / "bridge" / "bridge.json").read_text())
    # The oval is 2 x 20 m + 2 pi x 5 m = 71.4 m: a lap in 25 s needs 2.9 m/s on average.
    assert summary["time"] == pytest.approx(DRIVE_S, abs=0.05)
    assert summary["collisions"] == 0
    assert summary["laps"] >= 1 and summary["progress"] > 1.0


# The cross-vendor case: the simulator on ROS 2 (rclpy, Fast DDS), the env on Cyclone DDS:
# odometry (the poses checked) and scans in, /drive and /initialpose out.
@pytest.mark.parametrize("bridge_t", ["dds", "rclpy"], ids=["dds", "cross_vendor"])
def test_env_on_sim_ros_drives_resets_and_detects_collisions(request, bridge_t, dds_env, tmp_path):
    from f1exp.config import compose
    from f1exp.envs.factory import build_env

    need_rclpy(request, bridge_t)
    bridge = launch(
        "f1exp.ros.bridge",
        dds_env,
        bridge_t,
        f"ros.bridge.rate={RATE}",
        f"hydra.run.dir={tmp_path}",
    )
    try:
        cfg = compose(
            [
                *SIM,
                "sim=ros",
                "env.lidar.noise_std=0",
                "ros.transport=dds",
                f"sim.timeout={STARTUP_S}",
            ]
        )
        env = build_env(cfg)
        obs, info = env.reset(seed=0)
        assert np.hypot(*(info["pose"][:2] - [0.0, -5.0])) < 0.05  # the oval's start
        assert env.observation_space.contains(obs)
        slow_left = np.array([0.3, -1.0], dtype=np.float32)  # 0.126 rad at 0.5 m/s
        for _ in range(50):  # 2 s
            obs, _, terminated, _, info = env.step(slow_left)
            assert not terminated
        # The same commands on the backend itself, in process, end in the same place, within
        # three steps' travel: the first commands can precede DDS endpoint matching (one on an
        # idle machine, two seen on a loaded one). A bridge that ignored the commands, or drove
        # at another speed or steering, would end a metre or a wide angle off.
        direct = build_env(compose([*SIM, "env.lidar.noise_std=0"]))
        direct.reset(seed=0)
        for _ in range(50):
            *_, expected = direct.step(slow_left)
        direct.close()
        assert np.abs(info["pose"] - expected["pose"]).max() < 3 * 0.5 * 0.04 + 1e-3
        assert info["total_progress"] == pytest.approx(expected["total_progress"], abs=1e-3)
        assert info["total_progress"] > 0.8 / 71.4 and not info["collision"]

        # Face the outer wall of the straight from 0.5 m away and drive into it.
        obs, info = env.reset(options={"pose": [10.0, -5.5, -np.pi / 2]})
        assert np.allclose(info["pose"], [10.0, -5.5, -np.pi / 2], atol=0.05)
        assert not info["collision"]
        steps = 0
        while steps < 50 and not info["collision"]:
            obs, _, terminated, _, info = env.step(np.array([0.0, -0.5], dtype=np.float32))
            steps += 1
        # 0.3 m from laser to wall at 1.6 m/s: about 0.1 s, a few steps of 0.04 s
        assert info["collision"] and terminated and steps < 10
        env.close()
    finally:
        stop(bridge)


# Two cars (ros.bridge.cars=2), both on the grid's first two slots close enough that each starts
# in the other's field of view: the opponent 0.3 m behind the ego and 0.6 m across.
TWO_CARS = ["ros.bridge.cars=2", "race.grid.spacing=0.3"]
STREAMS = ("/scan", "/ego_racecar/odom", "/opp_scan", "/opp_racecar/odom")


class Recorder:
    """Both cars' scans and odometry, by stamp, and the commands of both drivers."""

    def __init__(self) -> None:
        from f1exp.ros.settings import QosProfile, ros_domain_id
        from f1exp.ros.transport import make_transport

        self.transport = t = make_transport("dds", "f1exp_test_recorder", ros_domain_id())
        m, listen = t.msgs, QosProfile("reliable", 1000, "volatile")
        self.by_stamp: dict[tuple[int, int], dict] = {}
        self.drives = {"/drive": 0, "/opp_drive": 0}
        for topic, msg_type in zip(STREAMS, (m.LaserScan, m.Odometry) * 2, strict=True):
            t.subscribe(
                topic, msg_type, lambda msg, topic=topic: self._on_stream(topic, msg), listen
            )
        for topic in self.drives:
            t.subscribe(
                topic, m.AckermannDriveStamped, lambda _, k=topic: self._on_drive(k), listen
            )

    def _on_stream(self, topic, msg) -> None:
        stamp = (msg.header.stamp.sec, msg.header.stamp.nanosec)
        self.by_stamp.setdefault(stamp, {})[topic] = msg

    def _on_drive(self, topic) -> None:
        self.drives[topic] += 1

    def spin_until(self, done, timeout: float, what: str) -> None:
        import time

        end = time.monotonic() + timeout
        while not done():
            if time.monotonic() > end:
                raise AssertionError(f"timed out after {timeout} s waiting for {what}")
            self.transport.spin_once(0.05)

    def complete(self) -> list[dict]:
        """The steps of which all four streams came, in time order."""
        return [self.by_stamp[k] for k in sorted(self.by_stamp) if len(self.by_stamp[k]) == 4]


def test_two_drivers_race_their_cars_on_the_two_car_bridge(dds_env, tmp_path):
    """f1exp-drive for the ego and f1exp-drive ros.car=opp, each on its own car's topics."""
    from hydra.utils import instantiate

    from f1exp.config import compose
    from f1exp.envs.factory import build_lidar
    from f1exp.ros.convert import yaw_of

    from .conftest import sees_other_car, walls_only

    recorder = Recorder()
    drivers = [
        launch("f1exp.ros.drive", dds_env, "dds", *FTG, f"hydra.run.dir={tmp_path / car}", *extra)
        for car, extra in (("ego", []), ("opp", ["ros.car=opp"]))
    ]
    bridge = None
    try:
        # Both nodes are up once each publishes its stop commands on its own topic.
        recorder.spin_until(lambda: all(recorder.drives.values()), STARTUP_S, "both drivers")
        bridge = launch(
            "f1exp.ros.bridge",
            dds_env,
            "dds",
            *TWO_CARS,
            f"ros.bridge.rate={RATE}",
            f"ros.bridge.duration={DRIVE_S}",
            f"hydra.run.dir={tmp_path / 'bridge'}",
        )
        recorder.spin_until(lambda: bridge.poll() is not None, STARTUP_S + DRIVE_S / RATE, "bridge")
        assert bridge.returncode == 0, stop(bridge)
        recorder.transport.spin_once(0.5)  # the last samples in flight
    finally:
        for driver in drivers:
            stop(driver)
        if bridge is not None:
            stop(bridge)
        recorder.transport.close()
    summary = json.loads((tmp_path / "bridge" / "bridge.json").read_text())
    assert summary["time"] == pytest.approx(DRIVE_S, abs=0.05)
    # Both cars drove: over half a lap of the oval (71.4 m) each.
    assert summary["progress"] > 0.5 and summary["opp"]["progress"] > 0.5, summary

    steps = recorder.complete()
    assert len(steps) > 0.9 * DRIVE_S / 0.04, len(steps)
    cfg = compose([*SIM, *TWO_CARS])
    walls, lidar = walls_only(cfg), build_lidar(cfg.env)
    body = instantiate(cfg.vehicle).footprint
    seen = {"/scan": 0, "/opp_scan": 0}
    for step in steps:
        poses = {}
        for scan, odom in (STREAMS[:2], STREAMS[2:]):
            p = step[odom].pose.pose
            poses[scan] = np.array([p.position.x, p.position.y, yaw_of(p.orientation)])
        for (scan, own), other in zip(poses.items(), reversed(poses.values()), strict=True):
            ranges = np.asarray(step[scan].ranges)
            seen[scan] += sees_other_car(ranges, walls(own), lidar, body, own, other)
    assert seen["/scan"] > 0 and seen["/opp_scan"] > 0, seen  # each car saw the other
    first = steps[0]
    assert first["/opp_racecar/odom"].child_frame_id == "opp_racecar/base_link"
    assert first["/opp_scan"].header.frame_id == "opp_racecar/laser"
