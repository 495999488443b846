"""Scan-to-drive latency of the ROS 2 driver node over loopback, per transport and policy.

Starts `python -m f1exp.ros.drive agent=... ros.transport=...` as its own process, publishes
LaserScans (1080 beams, a noisy corridor) at --hz from a peer on the same transport, and times
each one until the /drive command that answers it (the node copies the scan's stamp into the
command's header). Both times are taken in this process, so the figure includes serialisation,
delivery both ways, preprocessing and the policy. Transports: dds (Cyclone DDS, no ROS) and
rclpy (ROS 2 Jazzy's rclpy on Fast DDS, the `ros` group), both held to UDP on loopback
(f1exp.ros.loopback). agent=dreamer uses an untrained agent of the configured size (same
compute as a trained one), saved as a temporary checkpoint; "echo" is a node that answers at
once (the transport's floor). Each (transport, agent) runs --repeats times, interleaved; the
table gives the median over runs of each run's p50 / p99 / max, and what the policy adds to the
echo node's figures on the same transport.

    uv run python experiments/bench_ros.py [overrides ...] [--scans 1000] [--hz 40]
        [--repeats 3] [--transports dds rclpy] [--agents echo ftg dreamer] [--nice N]

Config overrides (e.g. agent.policy.frozen=false) go first: --agents takes every word after it.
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
sys.path.insert(0, str(REPO / "experiments"))
from f1exp.machine import load_average, machine_line  # noqa: E402

WARMUP = 50  # scans not counted (first-call allocations, discovery settling)
# The transport's floor: a node that answers each scan at once with an empty command.
ECHO_NODE = """
import os, sys
if sys.argv[2] != "none":
    os.setpriority(os.PRIO_PROCESS, 0, int(sys.argv[2]))
from f1exp.ros.settings import QosProfile
from f1exp.ros.transport import StopOnSignal, make_transport, spin
t = make_transport(sys.argv[1], "f1exp_echo", int(os.environ["ROS_DOMAIN_ID"]))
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

    from f1exp.checkpoint import save_checkpoint
    from f1exp.config import compose
    from f1exp.dreamer import build_agent
    from f1exp.sensors.observation import ObservationContract

    cfg = compose(["agent=dreamer", *overrides])
    space = ObservationContract.from_env(cfg.env).observation_space()
    agent = build_agent(cfg, space, gym.spaces.Box(-1, 1, (2,), np.float32), torch.device("cpu"))
    path = folder / "untrained.pt"
    config = OmegaConf.to_container(cfg, resolve=True)
    save_checkpoint(path, {"config": config, "agent": agent.state_dict(), "counters": {}})
    return path


def measure(
    transport: str,
    agent: str,
    scans: int,
    hz: float,
    overrides: list[str],
    folder: Path,
    checkpoint: Path | None,
    nice: int | None,
) -> tuple[np.ndarray, int]:
    from f1exp.ros.settings import QosProfile
    from f1exp.ros.transport import make_transport

    cmd = [sys.executable, "-m", "f1exp.ros.drive", f"agent={agent}"]
    cmd += [f"ros.transport={transport}", f"hydra.run.dir={folder / agent}", *overrides]
    cmd.append(f"ros.driver.nice={'null' if nice is None else nice}")
    if agent == "echo":
        cmd = [sys.executable, "-c", ECHO_NODE, transport, str(nice).lower()]
    elif agent == "dreamer":
        cmd.append(f"checkpoint={checkpoint}")
    proc = subprocess.Popen(cmd, env=os.environ, stdout=subprocess.DEVNULL)
    t = make_transport(transport, "f1exp_bench", int(os.environ["ROS_DOMAIN_ID"]))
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
    parser.add_argument("--repeats", type=int, default=3, help="runs per transport and agent")
    parser.add_argument("--transports", nargs="+", default=["dds", "rclpy"])
    parser.add_argument(
        "--agents", nargs="+", default=["echo", "ftg", "dreamer"], help="echo: transport alone"
    )
    parser.add_argument(
        "--nice",
        type=int,
        default=None,
        help="priority of every process of the run, nodes and this one (ros.driver.nice)",
    )
    parser.add_argument("overrides", nargs="*", help="config overrides, e.g. model=size1m")
    args = parser.parse_args()
    if args.nice is not None:
        os.setpriority(os.PRIO_PROCESS, 0, args.nice)
    from f1exp.ros.loopback import loopback_env

    tmp = tempfile.TemporaryDirectory()
    for key, value in loopback_env(Path(tmp.name)).items():
        os.environ.setdefault(key, value)
    os.environ.setdefault("ROS_DOMAIN_ID", str(random.SystemRandom().randint(1, 200)))
    os.environ.setdefault("F1EXP_ROOT", str(REPO))
    overrides = ["~track", "~sim", *args.overrides]
    agents = list(args.agents)
    checkpoint = None
    if "dreamer" in agents:
        try:
            checkpoint = dreamer_checkpoint(Path(tmp.name), overrides)
        except ImportError as e:
            print(f"agent=dreamer skipped: f1exp.dreamer does not import ({e})")
            agents.remove("dreamer")
    runs: dict[tuple[str, str], list[tuple[float, float, float, int, int]]] = {}
    load_before = load_average()
    for _ in range(args.repeats):  # interleaved, so slow phases of a shared machine spread out
        for transport in args.transports:
            for agent in agents:
                values, lost = measure(
                    transport,
                    agent,
                    args.scans,
                    args.hz,
                    overrides,
                    Path(tmp.name),
                    checkpoint,
                    args.nice,
                )
                p50, p99 = np.percentile(values, [50, 99]) * 1e3
                runs.setdefault((transport, agent), []).append(
                    (p50, p99, values.max() * 1e3, len(values), lost)
                )
    tmp.cleanup()
    print(
        f"\n{machine_line(load_before)}\n"
        f"scan -> /drive latency over loopback, {args.hz:g} Hz, 1080 beams, "
        f"nice {args.nice}; median of {args.repeats} runs "
        f"(each: p50 / p99 / max of {args.scans - WARMUP} scans)"
    )
    print(
        f"{'transport':<10} {'agent':<8} {'scans':>6} {'lost':>5} {'p50 ms':>8} {'p99 ms':>8} "
        f"{'max ms':>8} {'+p50 ms':>8} {'+p99 ms':>8}  p99 of each run"
    )
    for (transport, agent), rows in runs.items():
        p50, p99, worst = (float(np.median([r[i] for r in rows])) for i in range(3))
        n, lost = sum(r[3] for r in rows), sum(r[4] for r in rows)
        echo = runs.get((transport, "echo"))
        added = ["", ""]
        if echo and agent != "echo":
            added = [
                f"{v - float(np.median([r[i] for r in echo])):8.2f}"
                for i, v in ((0, p50), (1, p99))
            ]
        each = " ".join(f"{r[1]:.2f}" for r in rows)
        print(
            f"{transport:<10} {agent:<8} {n:>6} {lost:>5} {p50:>8.2f} {p99:>8.2f} {worst:>8.2f} "
            f"{added[0]:>8} {added[1]:>8}  {each}"
        )


if __name__ == "__main__":
    main()
