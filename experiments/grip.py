"""How much grip each simulator gives the car, and how much of it a driver uses.

    uv run python experiments/grip.py [--out FILE]
        steady cornering on open ground in sim=mujoco and sim=single_track (sim.tyres=linear,
        f1tenth_gym's model, and saturating): the lateral acceleration v^2 / R of the circle the
        car drives holding a speed target and a steering angle, against friction's mu g
    uv run python experiments/grip.py --driver CHECKPOINT|pure_pursuit|ftg --sim single_track \
        [--tyres saturating] [--circuits Spielberg Monza] [--laps 2]
        the driver's laps (the leaderboard's rules: standing start, its speed envelope) and the
        lateral acceleration along them (v^2 times the driven path's curvature): a lap time
        under the raceline's that needs more than mu g is the simulator's, not the car's

Every figure comes from the simulators as configured (conf/sim/, conf/vehicle/f1tenth.yaml).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import mujoco
import numpy as np
from hydra.utils import instantiate
from omegaconf import OmegaConf

from f1exp.config import compose, group_option
from f1exp.machine import load_average, machine_line
from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.dynamics import GRAVITY

SIMS = [("mujoco", {}), ("single_track", {"tyres": "linear"}),
        ("single_track", {"tyres": "saturating"})]  # fmt: skip


def circle_radius(xy: np.ndarray) -> float:
    """Least-squares (Kasa) circle through the points: x^2 + y^2 + D x + E y + F = 0."""
    a = np.column_stack([xy[:, 0], xy[:, 1], np.ones(len(xy))])
    d, e, f = np.linalg.lstsq(a, -(xy**2).sum(axis=1), rcond=None)[0]
    return math.sqrt(d * d / 4 + e * e / 4 - f)


def steady_cornering(args) -> list[list]:
    vehicle = instantiate(group_option("vehicle", "f1tenth"))
    # the env's LiDAR on 3 beams: the scans are not read here
    sensor = compose([]).env.lidar
    lidar = LidarSensor(beams=3, fov=sensor.fov, max_range=sensor.max_range, min_range=0.0,
                        noise_std=0.0, offset=sensor.offset)  # fmt: skip
    # a circle of open ground: walls 5 m from its centre and beyond twice its radius
    shape = {"straight_length": 0.0, "radius": args.open_radius, "width": 2 * args.open_radius - 10}
    track = instantiate(OmegaConf.merge(group_option("track", "oval"), shape))
    rows = []
    for name, extra in SIMS:
        sim = instantiate(OmegaConf.merge(group_option("sim", name), extra))(
            track=track, vehicle=vehicle, lidar=lidar
        )
        label = name + (f" tyres={extra['tyres']}" if extra else "")
        for speed in args.speeds:
            for steer in args.steers:
                sim.reset(track.pose_at(0.0), speed=speed)
                steps = round(args.hold / sim.control_dt)
                poses = np.array([sim.step(steer, speed).pose for _ in range(steps)])
                tail = poses[-round(args.fit / sim.control_dt) :, :2]
                v = sim.state.speed
                rows.append([label, speed, steer, v, v * v / circle_radius(tail)])
        sim.close()
    return rows


def path_lateral_acceleration(xy: np.ndarray, speeds: np.ndarray, smooth: int) -> np.ndarray:
    """v^2 kappa along a driven path (kappa: the circle through each three successive points,
    averaged over `smooth` samples)."""
    a, b, c = xy[:-2], xy[1:-1], xy[2:]
    sides = np.prod([np.linalg.norm(u - w, axis=1) for u, w in ((b, a), (c, b), (a, c))], axis=0)
    cross = np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])
    kappa = np.divide(2.0 * cross, sides, out=np.zeros_like(sides), where=sides > 1e-12)
    kappa = np.convolve(kappa, np.ones(smooth) / smooth, mode="same")
    return speeds[1:-1] ** 2 * kappa


def driver_laps(args) -> list[list]:
    from f1exp.evaluation import evaluation_config
    from f1exp.evaluation.adoption import adopt_checkpoint_contract
    from f1exp.evaluation.harness import run_episodes

    rows = []
    for circuit in args.circuits:
        overrides = ["experiments=leaderboard", f"sim={args.sim}", f"track.name={circuit}",
                     f"eval.laps={args.laps}", "eval.episodes=1"]  # fmt: skip
        if args.tyres:
            overrides.append(f"sim.tyres={args.tyres}")
        if args.driver in ("pure_pursuit", "ftg"):
            overrides.append(f"agent={args.driver}")
        else:
            overrides += ["agent=dreamer", f"checkpoint={args.driver}", "agent.policy.latent=mode"]
        cfg = compose(overrides)
        cfg = evaluation_config(adopt_checkpoint_contract(cfg, overrides))
        _, (run,) = run_episodes(cfg)
        ay = path_lateral_acceleration(np.asarray(run.trajectory), np.asarray(run.speeds), 5)
        grip = float(cfg.vehicle.mu) * GRAVITY
        best = min(run.lap_times) if run.lap_times else None
        rows.append([circuit, run.laps, best, run.end_reason, *np.percentile(ay, [50, 95, 99]),
                     ay.max(), float((ay > grip).mean()), float(np.max(run.speeds))])  # fmt: skip
    return rows


def table(head: list[str], rows: list[list]) -> str:
    cells = [[f"{v:.2f}" if isinstance(v, float) else str(v) for v in r] for r in rows]
    widths = [max(len(h), *(len(r[i]) for r in cells)) for i, h in enumerate(head)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True))]
    lines += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in cells]
    return "\n".join(lines)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--speeds", type=float, nargs="+", default=[3.0, 5.0, 7.0], help="m/s targets")
    p.add_argument("--steers", type=float, nargs="+", default=[0.05, 0.1, 0.2, 0.4],
                   help="rad, held steering angles")  # fmt: skip
    p.add_argument("--hold", type=float, default=4.0, help="s each pair is held")
    p.add_argument("--fit", type=float, default=1.6, help="s at the end the circle is fitted to")
    p.add_argument("--open-radius", type=float, default=40.0, help="m, the open ground's size")
    p.add_argument("--driver", help="a checkpoint, pure_pursuit or ftg: its laps instead")
    p.add_argument("--sim", default="single_track")
    p.add_argument("--tyres", choices=["linear", "saturating"], help="sim=single_track's tyres")
    p.add_argument("--circuits", nargs="+", default=["Spielberg", "Oschersleben", "Monza"])
    p.add_argument("--laps", type=int, default=2)
    p.add_argument("--out", type=Path, help="also write the table here")
    args = p.parse_args()
    import torch

    torch.set_num_threads(1)
    grip = instantiate(group_option("vehicle", "f1tenth")).mu * GRAVITY
    load_before, lines = load_average(), []
    if args.driver:
        tyres = args.tyres or "as configured"
        lines.append(f"{args.driver} on sim={args.sim} tyres={tyres}, {args.laps} laps from a "
                     f"standing start; mu g = {grip:.2f} m/s^2")  # fmt: skip
        head = ["circuit", "laps", "best lap s", "ended", "a_y p50", "p95", "p99", "max",
                "share > mu g", "v max"]  # fmt: skip
        lines.append(table(head, driver_laps(args)))
    else:
        lines.append(f"steady cornering, {args.hold} s held, circle of the last {args.fit} s; "
                     f"mu g = {grip:.2f} m/s^2")  # fmt: skip
        head = ["sim", "target m/s", "steer rad", "speed m/s", "a_y m/s^2"]
        lines.append(table(head, steady_cornering(args)))
    text = "\n".join([f"{machine_line(load_before)}; mujoco {mujoco.__version__}", *lines])
    print(text)
    if args.out:
        args.out.write_text(text + "\n")


if __name__ == "__main__":
    main()
