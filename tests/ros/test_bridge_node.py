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
        # The same commands on the backend itself, in process, end in the same place
        # (within a step's travel: the very first command can precede DDS endpoint matching).
        direct = build_env(compose([*SIM, "env.lidar.noise_std=0"]))
        direct.reset(seed=0)
        for _ in range(50):
            *_, expected = direct.step(slow_left)
        direct.close()
        assert np.abs(info["pose"] - expected["pose"]).max() < 0.5 * 0.04 + 1e-3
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
