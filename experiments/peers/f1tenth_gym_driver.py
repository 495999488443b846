"""f1tenth_gym driven by pure pursuit, timed: the peer side of bench_sim.py --env.

Runs inside the isolated f1tenth_gym environment that bench_sim.py creates (it imports f110_gym, not
f1exp). It makes f1tenth_gym's env, --agents cars (num_agents), RK4 at --timestep, on the map that
bench_sim wrote from our track's walls, the cars at the centerline file's start poses, drives it a
little (numba compiles), prints one JSON line describing it, then answers each JSON request read
from stdin with one JSON line:

- {"scan": [x, y, yaw]}: {"ranges": [...]}, its scan from that sensor pose without noise;
- {"steps": N}: {"cpu": s, "wall": s, "resets": k}: a reset at the start poses (untimed), then
  N control steps, each --control-dt / --timestep env.step calls with the same [steer, speed]
  per car (f1tenth_gym steps its physics at --timestep and scans every car at every one of
  those steps). Each car's steering comes from bench_sim's pure pursuit of the centerline,
  computed outside the timing; when env.step says done (a crash of the ego, car 0, or of a car
  into it), the env resets at the start poses inside the timing.
  CPU seconds are this process's.

Nothing but those JSON lines goes to stdout.

    python f1tenth_gym_driver.py --map DIR/track --centerline DIR/centerline.npz < requests.jsonl
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
import types


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--map", required=True, help="the map's YAML path without .yaml (PGM beside)")
    p.add_argument(
        "--centerline", required=True, help=".npz: xy every ds metres, ds, starts (cars x 3)"
    )
    p.add_argument("--agents", type=int, default=1, help="cars (f1tenth_gym's num_agents)")
    p.add_argument("--control-dt", type=float, default=0.04, help="s per control step")
    p.add_argument("--timestep", type=float, default=0.01, help="s, f1tenth_gym's physics step")
    p.add_argument("--speed", type=float, default=4.0, help="m/s, pure-pursuit target")
    p.add_argument("--lookahead", type=float, default=1.0, help="m, pure pursuit")
    p.add_argument("--wheelbase", type=float, required=True, help="m, pure pursuit")
    return p.parse_args()


class Pursuit:
    """bench_sim's pure pursuit of the point `lookahead` metres ahead on the centerline, here on
    the centerline sampled every ds metres: the nearest sample, searched near the last one (so
    that the legs of a hairpin are not confused), stands for the projection."""

    def __init__(self, xy, ds: float, lookahead: float, wheelbase: float):
        import numpy as np

        self.xy, self.lookahead, self.wheelbase = xy, lookahead, wheelbase
        self.ahead = round(lookahead / ds)
        self.window = np.arange(-round(1.0 / ds), round(3.0 / ds))  # 1 m back, 3 m ahead
        self.k = 0

    def reset(self, x: float, y: float) -> None:
        """At a start pose: the nearest sample of the whole centerline."""
        d = self.xy - (x, y)
        self.k = int((d * d).sum(axis=1).argmin())

    def __call__(self, x: float, y: float, yaw: float) -> float:
        idx = (self.k + self.window) % len(self.xy)
        d = self.xy[idx] - (x, y)
        self.k = int(idx[(d * d).sum(axis=1).argmin()])
        tx, ty = self.xy[(self.k + self.ahead) % len(self.xy)]
        alpha = math.atan2(ty - y, tx - x) - yaw
        return math.atan2(2.0 * self.wheelbase * math.sin(alpha), self.lookahead)


def main() -> None:
    args = parse_args()
    out, sys.stdout = sys.stdout, sys.stderr  # the libraries' prints must not mix with the JSON
    # f110_env.py imports pyglet.gl for its renderer, and pyglet opens a display when imported
    # (its shadow window), which a headless machine has not; nothing here renders.
    pyglet = types.ModuleType("pyglet")
    pyglet.options, pyglet.gl = {}, types.ModuleType("pyglet.gl")
    sys.modules.update({"pyglet": pyglet, "pyglet.gl": pyglet.gl})
    import gym
    import numba
    import numpy as np
    from f110_gym.envs.base_classes import Integrator, RaceCar

    # disable_env_checker: gym 0.26's checker asserts spaces that F110Env does not define
    env = gym.make(
        "f110_gym:f110-v0",
        map=args.map,
        map_ext=".pgm",
        num_agents=args.agents,
        timestep=args.timestep,
        integrator=Integrator.RK4,
        disable_env_checker=True,
    )
    line = np.load(args.centerline)
    starts = line["starts"][: args.agents]
    if len(starts) != args.agents:
        raise SystemExit(f"--agents {args.agents}: {args.centerline} has {len(starts)} starts")
    cars = [
        Pursuit(line["xy"], float(line["ds"]), args.lookahead, args.wheelbase)
        for _ in range(args.agents)
    ]
    substeps = round(args.control_dt / args.timestep)

    def start():
        for car, (x, y, _) in zip(cars, starts, strict=True):
            car.reset(x, y)
        return env.reset(poses=starts)[0]

    def run(steps: int) -> dict:
        obs, cpu, wall, resets = start(), 0.0, 0.0, 0
        for _ in range(steps):
            poses = zip(obs["poses_x"], obs["poses_y"], obs["poses_theta"], strict=True)
            steers = [car(*pose) for car, pose in zip(cars, poses, strict=True)]
            action = np.array([[steer, args.speed] for steer in steers])
            c, w = time.process_time(), time.perf_counter()
            for _ in range(substeps):
                obs, _, done, _ = env.step(action)
                if done:
                    obs, *_ = env.reset(poses=starts)
                    resets += 1
                    break
            cpu += time.process_time() - c
            wall += time.perf_counter() - w
            if done:
                start()
        return {"cpu": cpu, "wall": wall, "resets": resets}

    def reply(obj: dict) -> None:
        out.write(json.dumps(obj) + "\n")
        out.flush()

    run(25)  # numba compiles the dynamics and the scan on their first calls
    scanner = RaceCar.scan_simulator
    reply(
        {
            "gym": gym.__version__,
            "numpy": np.__version__,
            "numba": numba.__version__,
            "python": sys.version.split()[0],
            "substeps": substeps,
            "beams": scanner.num_beams,
            "fov": scanner.fov,
            "map px": [scanner.map_width, scanner.map_height],
        }
    )
    for request in map(json.loads, sys.stdin):
        if "scan" in request:
            pose = np.asarray(request["scan"], dtype=np.float64)
            reply({"ranges": scanner.scan(pose, None).tolist()})
        else:
            reply(run(request["steps"]))


if __name__ == "__main__":
    main()
