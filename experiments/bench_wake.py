"""What one policy step costs after the CPU has idled, by how long it idled.

A driver node at 40 Hz sleeps about 24 ms between two scans. On some machines (this project's
2-core VM among them) code that runs right after such a sleep is several times slower than the
same code back to back: caches and branch predictors come back cold (the hypervisor runs other
tenants on the core meanwhile), and no user-space setting brings them back. This benchmark
separates that effect from the transport: in one process, `Policy.act` on a fresh observation
after each kind of wait, FTG and Dreamer (an untrained agent of the configured size, frozen
readout, one torch thread, as f1exp-drive runs it; its `prepare()` runs right after `act`, as in
the node). bench_ros.py measures the whole scan -> /drive path.

    uv run python experiments/bench_wake.py [overrides ...] [--calls 300] [--repeats 3]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "experiments"))
from bench_ros import dreamer_checkpoint  # noqa: E402

from f1exp.machine import load_average, machine_line  # noqa: E402

WARMUP = 30  # calls not counted per run


def spin(seconds: float) -> None:
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        pass


WAITS = {  # what happens between two calls
    "back to back": lambda: None,
    "sleep 0.2 ms": lambda: time.sleep(0.0002),
    "sleep 2 ms": lambda: time.sleep(0.002),
    "sleep 10 ms": lambda: time.sleep(0.010),
    "sleep 24 ms (40 Hz)": lambda: time.sleep(0.024),
    "busy 24 ms": lambda: spin(0.024),
}


def policies(overrides: list[str], folder: Path) -> dict:
    import torch

    from f1exp.agents.build import build_policy
    from f1exp.config import compose
    from f1exp.sensors.observation import ObservationContract

    torch.set_num_threads(1)  # ros.driver.torch_threads
    checkpoint = dreamer_checkpoint(folder, overrides)
    out = {}
    for agent in ("ftg", "dreamer"):
        cfg = compose([f"agent={agent}", f"checkpoint={checkpoint}", *overrides])
        space = ObservationContract.from_env(cfg.env).observation_space()
        out[agent] = (build_policy(cfg, space, "cpu"), cfg.env)
    return out


def measure(policy, env, wait, calls: int, rng) -> np.ndarray:
    from f1exp.sensors.observation import ObservationContract

    contract = ObservationContract.from_env(env)

    def observation():
        scan = rng.uniform(0.5, 10.0, contract.scan.beams)
        return contract.observe(scan, 2.0, 0.1, np.zeros(2, np.float32))

    times = []
    policy.reset()
    for _ in range(calls):
        obs = observation()
        wait()
        start = time.perf_counter()
        policy.act(obs)
        times.append(time.perf_counter() - start)
        if hasattr(policy, "prepare"):
            policy.prepare()  # off the measured path, as the node runs it after publishing
    return np.array(times[WARMUP:]) * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("overrides", nargs="*", help="config overrides, e.g. model=size1m")
    args = parser.parse_args()
    os.environ.setdefault("F1EXP_ROOT", str(REPO))
    tmp = tempfile.TemporaryDirectory()
    drivers = policies(["~track", "~sim", *args.overrides], Path(tmp.name))
    rng = np.random.default_rng(0)
    runs: dict[tuple[str, str], list[tuple[float, float]]] = {}
    load_before = load_average()
    for _ in range(args.repeats):  # interleaved: slow phases of a shared machine spread out
        for name, (policy, env) in drivers.items():
            for label, wait in WAITS.items():
                t = measure(policy, env, wait, args.calls, rng)
                runs.setdefault((name, label), []).append(
                    (float(np.median(t)), float(np.percentile(t, 99)))
                )
    print(
        f"\n{machine_line(load_before)}\n"
        f"Policy.act after a wait, 1 torch thread; median over "
        f"{args.repeats} runs of each run's p50 / p99 ({args.calls - WARMUP} calls)"
    )
    header = f"{'agent':8s} {'wait before the call':22s} {'p50 ms':>8s} {'p99 ms':>8s}"
    print(f"{header}  x back to back")
    for (name, label), values in runs.items():
        p50, p99 = np.median(np.array(values), axis=0)
        base = np.median(np.array(runs[(name, "back to back")]), axis=0)[0]
        print(f"{name:8s} {label:22s} {p50:8.3f} {p99:8.3f}  {p50 / base:6.1f}")


if __name__ == "__main__":
    main()
