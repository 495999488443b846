"""Scan-to-drive latency of the ROS 2 driver node over Cyclone DDS (loopback), per policy.

Starts `python -m f1exp.ros.drive agent=...` as its own process, publishes LaserScans (1080 beams,
a noisy corridor) at --hz, and times each one until the /drive command that answers it (the node
copies the scan's stamp into the command's header). Both times are taken in this process, so
the figure includes serialisation, DDS delivery both ways, preprocessing and the policy.
agent=dreamer uses an untrained agent of the configured size (same compute as a trained one),
saved as a temporary checkpoint; "echo" is a node that answers at once (the transport's floor).

    uv run python experiments/bench_ros.py [--scans 1000] [--hz 40] [--agents ftg dreamer]
"""

from __future__ import annotations

import argparse
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
LOOPBACK_URI = (
    "<CycloneDDS><Domain><General><Interfaces>"
    '<NetworkInterface address="127.0.0.1" multicast="true"/>'
    "</Interfaces></General></Domain></CycloneDDS>"
)
WARMUP = 50  # scans not counted (first-call allocations, discovery settling)
# The transport's floor: a node that answers each scan at once with an empty command.
ECHO_NODE = """
import os
from f1exp.ros.dds_transport import DdsTransport
from f1exp.ros.settings import QosProfile
from f1exp.ros.transport import StopOnSignal, spin
t = DdsTransport(int(os.environ["ROS_DOMAIN_ID"]))
m = t.msgs
pub = t.publisher("/drive", m.AckermannDriveStamped, QosProfile("reliable", 10, "volatile"))
answer = lambda s: pub(m.AckermannDriveStamped(header=s.header))
t.subscribe("/scan", m.LaserScan, answer, QosProfile("best_effort", 1, "volatile"))
spin(t, 0.01, lambda: None, StopOnSignal())
"""
STARTUP_S = 120.0


def dreamer_checkpoint(folder: Path, overrides: list[str]) -> Path:
    import gymnasium as gym
    import torch
    from omegaconf import OmegaConf

    from f1exp.config import compose
    from f1exp.dreamer import build_agent
    from f1exp.dreamer.checkpoint import save_checkpoint
    from f1exp.sensors.observation import observation_space

    cfg = compose(["agent=dreamer", *overrides])
    space = observation_space(cfg.env.lidar.beams, cfg.env.lidar.downsample)
    agent = build_agent(cfg, space, gym.spaces.Box(-1, 1, (2,), np.float32), torch.device("cpu"))
    path = folder / "untrained.pt"
    config = OmegaConf.to_container(cfg, resolve=True)
    save_checkpoint(path, {"config": config, "agent": agent.state_dict(), "counters": {}})
    return path


def measure(
    agent: str, scans: int, hz: float, overrides: list[str], folder: Path
) -> tuple[np.ndarray, int]:
    from f1exp.ros.dds_transport import DdsTransport
    from f1exp.ros.settings import QosProfile

    cmd = [sys.executable, "-m", "f1exp.ros.drive", f"agent={agent}", "ros.transport=dds"]
    cmd += [f"hydra.run.dir={folder / agent}", *overrides]
    if agent == "echo":
        cmd = [sys.executable, "-c", ECHO_NODE]
    elif agent == "dreamer":
        cmd.append(f"checkpoint={dreamer_checkpoint(folder, overrides)}")
    proc = subprocess.Popen(cmd, env=os.environ, stdout=subprocess.DEVNULL)
    t = DdsTransport(int(os.environ["ROS_DOMAIN_ID"]))
    m = t.msgs
    reliable = QosProfile("reliable", 10, "volatile")
    publish = t.publisher("/scan", m.LaserScan, reliable)
    sent: dict[int, float] = {}
    latency: dict[int, float] = {}

    def on_drive(msg) -> None:
        seq = msg.header.stamp.sec
        if seq in sent and seq not in latency:
            latency[seq] = time.perf_counter() - sent[seq]

    t.subscribe(
        "/drive", m.AckermannDriveStamped, on_drive, QosProfile("reliable", 100, "volatile")
    )
    angles = np.linspace(-2.35, 2.35, 1080)
    with np.errstate(divide="ignore"):
        corridor = np.minimum(1.0 / np.abs(np.sin(angles)), 30.0)
    rng = np.random.default_rng(0)
    try:
        # Wait until the node answers (DDS discovery, imports, model load).
        deadline = time.monotonic() + STARTUP_S
        probe = -1
        while not latency and time.monotonic() < deadline and proc.poll() is None:
            probe -= 1
            sent = {probe: time.perf_counter()}
            publish(
                m.LaserScan(
                    header=m.Header(stamp=m.Time(sec=probe)),
                    angle_min=-2.35,
                    angle_increment=4.7 / 1079,
                    ranges=corridor.tolist(),
                )
            )
            t.spin_once(0.2)
        if not latency:
            raise RuntimeError(f"agent={agent}: the driver node never answered")
        sent, latency = {}, {}
        period, start = 1.0 / hz, time.perf_counter()
        for seq in range(scans):
            ranges = (corridor + rng.normal(0, 0.01, corridor.shape)).tolist()
            msg = m.LaserScan(
                header=m.Header(stamp=m.Time(sec=seq)),
                angle_min=-2.35,
                angle_increment=4.7 / 1079,
                range_max=30.0,
                ranges=ranges,
            )
            while (wait := start + seq * period - time.perf_counter()) > 0:
                t.spin_once(wait)
            sent[seq] = time.perf_counter()
            publish(msg)
        t.spin_once(0.5)
        end = time.perf_counter() + 0.5
        while time.perf_counter() < end:
            t.spin_once(0.05)
    finally:
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=30)
        t.close()
    lost = scans - len(latency)
    values = np.array([latency[s] for s in sorted(latency) if s >= WARMUP])
    return values, lost


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scans", type=int, default=1000)
    parser.add_argument("--hz", type=float, default=40.0, help="scan rate (Hokuyo UST-10LX: 40)")
    parser.add_argument(
        "--agents", nargs="+", default=["echo", "ftg", "dreamer"], help="echo: DDS alone"
    )
    parser.add_argument("overrides", nargs="*", help="config overrides, e.g. model=size1m")
    args = parser.parse_args()
    os.environ.setdefault("CYCLONEDDS_URI", LOOPBACK_URI)
    os.environ.setdefault("ROS_DOMAIN_ID", str(random.SystemRandom().randint(1, 200)))
    os.environ.setdefault("F1EXP_ROOT", str(REPO))
    overrides = ["~track", "~sim", *args.overrides]
    agents = list(args.agents)
    if "dreamer" in agents:
        try:
            import f1exp.dreamer  # noqa: F401
        except ImportError as e:
            print(f"agent=dreamer skipped: f1exp.dreamer does not import ({e})")
            agents.remove("dreamer")
    rows = []
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        for agent in agents:
            values, lost = measure(agent, args.scans, args.hz, overrides, Path(tmp))
            p50, p99 = np.percentile(values, [50, 99]) * 1e3
            rows.append((agent, len(values), lost, p50, p99, values.max() * 1e3))
    print(
        f"\nscan -> /drive latency over DDS loopback, {args.hz:g} Hz, {os.cpu_count()} CPUs, "
        f"load average {load_before:.1f} before, {os.getloadavg()[0]:.1f} after"
    )
    print(f"{'agent':<8} {'scans':>6} {'lost':>5} {'p50 ms':>8} {'p99 ms':>8} {'max ms':>8}")
    for agent, n, lost, p50, p99, worst in rows:
        print(f"{agent:<8} {n:>6} {lost:>5} {p50:>8.2f} {p99:>8.2f} {worst:>8.2f}")


if __name__ == "__main__":
    main()
