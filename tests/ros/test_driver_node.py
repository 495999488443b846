"""The driver node as a process (`python -m f1exp.ros.drive agent=ftg`), over loopback DDS.

Each test runs for every pair of middlewares (conftest.PAIRS): the node and its peer both on
Cyclone DDS, both on the real ROS 2 stack (rclpy on Fast DDS), and the node on Cyclone DDS with
an rclpy peer (cross-vendor: scan and odometry in, /drive out).
"""

from __future__ import annotations

import math
import signal
import subprocess
import sys

import numpy as np
import pytest

pytestmark = pytest.mark.integration  # node processes talking over DDS

TIMEOUT = 0.1  # ros.driver.watchdog_timeout, s
PERIOD = 0.01  # ros.driver.watchdog_period, s
SCAN_DT = 0.025  # s between scans (40 Hz)
STARTUP_S = 60.0  # imports and DDS discovery on a busy 2-core machine


def corridor(n=1080, fov=4.7, half_width=1.0):
    """Ranges from the middle of a straight corridor: r = half_width / |sin(angle)|, <= 30 m."""
    a = np.linspace(-fov / 2, fov / 2, n)
    with np.errstate(divide="ignore"):
        return np.minimum(half_width / np.abs(np.sin(a)), 30.0)


@pytest.fixture
def driver_args():
    return []


@pytest.fixture
def driver(pair, dds_env, peer, tmp_path, driver_args):
    cmd = [sys.executable, "-m", "f1exp.ros.drive", "agent=ftg", "~track", "~sim"]
    cmd += [f"hydra.run.dir={tmp_path}", f"ros.transport={pair[0]}", *driver_args]
    proc = subprocess.Popen(
        cmd, env=dds_env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    try:
        # Before its first scan the node publishes speed 0 every watchdog period.
        peer.wait_for(lambda: peer.drives or proc.poll() is not None, STARTUP_S, "the node")
        assert proc.poll() is None, proc.stdout.read()
        yield proc
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
        out = proc.communicate(timeout=30)[0]
        print(out)


def stream(peer, ranges_list, speed=2.0, **kw) -> float:
    """Publish odometry and a scan every SCAN_DT; returns when the last scan was sent."""
    for ranges in ranges_list:
        peer.publish_odom(peer.odom(speed))
        peer.publish_scan(peer.scan(ranges, **kw))
        sent = peer.time.monotonic()
        peer.spin_for(SCAN_DT)
    return sent


def commands(peer, since=0.0):
    return [(t, d.drive.steering_angle, d.drive.speed) for t, d in peer.drives if t >= since]


def test_drives_then_watchdog_stops_when_scans_stop(driver, peer):
    assert all(speed == 0.0 for _, _, speed in commands(peer))  # stopped until a scan
    last_scan = stream(peer, [corridor()] * 40)
    moving = [c for c in commands(peer) if c[2] > 0]
    assert len(moving) >= 30  # one command per scan (a few may still be in flight)
    assert all(abs(steer) < 0.05 for _, steer, _ in moving)  # straight down the corridor
    peer.spin_for(3 * TIMEOUT)
    after = commands(peer, since=last_scan)
    stops = [t for t, _, speed in after if speed == 0.0]
    assert stops, "no stop command after the scans stopped"
    # Not before the timeout, and within the timeout plus one watchdog period and some slack
    # for a loaded machine; then a stop every period.
    assert TIMEOUT <= stops[0] - last_scan <= TIMEOUT + PERIOD + 0.05
    assert all(speed == 0.0 for t, _, speed in after if t >= stops[0])
    assert len(stops) >= 5
    driver.send_signal(signal.SIGINT)
    assert driver.wait(timeout=30) == 0


def test_bad_scans_never_crash_the_node_nor_give_nan(pair, driver, peer):
    good = corridor()
    bad = {
        "nan": np.full(1080, np.nan),
        "inf": np.full(1080, np.inf),
        "negative": np.full(1080, -1.0),
        "-inf mix": np.where(np.arange(1080) % 2, -np.inf, good),
    }
    for ranges in bad.values():
        stream(peer, [ranges] * 4)
    for n in (720, 1081, 1, 0, 4000):
        stream(peer, [corridor(n)] * 4, increment=4.7 / max(n - 1, 1))
    stream(peer, [good] * 4, increment=math.nan)
    stream(peer, [good] * 8)
    assert driver.poll() is None
    cmds = commands(peer)
    assert all(math.isfinite(steer) and math.isfinite(speed) for _, steer, speed in cmds)
    assert all(abs(steer) <= 0.4189 + 1e-6 for _, steer, _ in cmds)
    assert cmds[-1][2] > 0  # still driving on good scans
    driver.send_signal(signal.SIGINT)
    out = driver.communicate(timeout=30)[0]
    assert driver.returncode == 0, out
    assert f"on {'Rclpy' if pair[0] == 'rclpy' else 'Dds'}Transport" in out
    assert "720 beams" in out and "resampling by angle" in out
    assert "refusing scans of 0 beams" in out
    assert out.count("every nan rad") == 1  # one line per change, not per scan


@pytest.mark.parametrize("driver_args", [["ros.use_sim_time=true"]])
def test_use_sim_time_stamps_from_clock(driver, peer, driver_args):
    """With use_sim_time the node's own stamps (its watchdog stops) follow /clock, as a ROS 2
    node's do; commands answering a scan keep the scan's stamp."""
    from f1exp.ros.convert import seconds, time_msg

    def stop_stamps(since):
        return [seconds(d.header.stamp) for t, d in peer.drives if t > since]

    # Before any /clock, sim time is 0 (ROS 2's rule), far from the wall clock's ~1.8e9 s.
    start = peer.time.monotonic()
    peer.spin_for(0.1)
    assert max(stop_stamps(0.0)) < 1.0
    sim = 1000.0
    while (waited := peer.time.monotonic() - start) < 5.0 and not any(
        s >= sim for s in stop_stamps(0.0)
    ):
        sim += 0.01
        peer.publish_clock(peer.msgs.Clock(clock=time_msg(peer.msgs, sim)))
        peer.spin_for(0.01)
    assert waited < 5.0, "no stamp ever followed /clock"
    sent = peer.time.monotonic()
    for _ in range(20):
        sim += 0.01
        peer.publish_clock(peer.msgs.Clock(clock=time_msg(peer.msgs, sim)))
        peer.spin_for(0.01)
    late = stop_stamps(sent + 0.05)
    assert late and all(999.0 < s <= sim + 1e-6 for s in late)
    stream(peer, [corridor()] * 3)  # a scan stamped 0: its command says 0, not the clock
    assert any(seconds(d.header.stamp) == 0.0 and d.drive.speed > 0 for _, d in peer.drives)
