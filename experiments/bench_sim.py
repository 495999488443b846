"""Simulation backends without the env: control steps/s with a scan every step, LiDAR scan time,
physics step time, and the cost of each wall representation for rays; with `--env`, the full env
against f1tenth_gym, run side by side.

    uv run python experiments/bench_sim.py [--backends mujoco single_track] [--steps 2000]
        [--tracks oval spielberg] [--ray-geoms mesh box]
        [--env [--workers 1 2] [--repeats 5] [--control-dt 0.04] [--cars 2 [--chunks 50]]
               [--peer f1tenth_gym|none]
               [--f1tenth-gym-source git+https://github.com/f1tenth/f1tenth_gym@main]]

Backends come from conf/sim/<name>.yaml, the car from conf/vehicle/f1tenth.yaml, the LiDAR
from conf/env/default.yaml (1080 beams, noise off: the backends return exact ranges). Each run
drives a pure-pursuit controller along the centerline (computed outside the timed calls) and
counts reset + step + scan per control step; a crash resets at the start, inside the timing.
Spielberg comes from <repo>/../shared/tracks (skipped with a note when absent). `--control-dt`
sets sim.control_dt for every backend. A backend `mujoco:mujoco` is sim=mujoco with
sim.lidar_caster=mujoco (mj_multiRay). Rates are given per CPU second of the process that steps
(steps/s per core: what one core delivers, unaffected by other processes waiting for the same
cores) and per wall-clock second; the machine line at the end gives the load average before and
after the runs.

`--env` times f1exp.make_env's full RaceEnv (noise off) driven by the same pure pursuit on Spielberg
(the oval without it, or with `--env-track oval`); one control step is one env.step: the backend's
physics for control_dt and one 1080-beam scan. With `--workers` N > 1, N such envs step together in
N worker processes (f1exp.envs.vector, as trainer.workers=process), timed per wall second for all
envs together (random actions). Beside them runs f1tenth_gym (`--peer`, on by default), interleaved:
each of the `--repeats` rounds runs every backend, then f1tenth_gym, for `--steps` control steps
each; the table gives medians and the ratios to the first backend and to f1tenth_gym from this run.
With `--cars` N > 1 each round also times N cars racing in f1exp.make_parallel_env (one fleet: every
car's LiDAR sees the others' bodies, car-car contact checked every step) on the race grid
(conf/race/default.yaml), each car under its own pure pursuit, one control step advancing every car;
a crash of any car resets the race inside the timing. Its rows give the ratio to the same backend's
one-car env ("x 1 car"; per round too, and, with `--chunks` > 0, from both envs stepped in
alternating chunks of `--chunk` steps after the rounds, which a host's drifting speed affects
least), and f1tenth_gym runs at num_agents=N from the same grid poses beside its one-car run.
f1tenth_gym (f110_gym's F110Env through gym.make, one car, RK4 at 0.01 s, 1080 beams over 4.7
rad, its defaults) steps its physics at 0.01 s and scans at every physics step, so one
control step there is control_dt / 0.01 env.step calls (4 RK4 steps and 4 scans at 25 Hz), each with
its iTTC crash check. It drives on a map rasterised in the run from the same track's walls at 0.05
m/px (experiments/peers/f1tenth_map.py: the road free, the rest occupied), under the same pure
pursuit (the centerline shipped to the driver every 0.02 m), the same speed target, from the
centerline's start (its pose is the centre of gravity, ours base_link), in its own process
(experiments/peers/f1tenth_gym_driver.py); the output gives the median difference between its scan
and our exact one at the start pose (its scan reads up to a pixel long).

f1tenth_gym is not on PyPI. On first use it is installed into its own environment,
~/.cache/f1exp/peers/f1tenth_gym, from `--f1tenth-gym-source` at its ref (a `git+URL@ref`, or a
local git directory or checkout as PATH[@ref]; ref a branch or tag, default main): what is
installed beside it and why is in experiments/peers/f1tenth_gym.py; a stamp file names what was
installed, and a change of commit or versions reinstalls. pyglet and PyOpenGL (its renderer) are
not installed: the driver stands in for pyglet, as nothing renders. When the source cannot be
reached or the install fails, the reason is printed and the table has no f1tenth_gym columns.
Not a test.
"""

from __future__ import annotations

import argparse
import math
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np
from hydra.utils import instantiate
from peers.f1tenth_gym import SOURCE, F1tenthGym, f1tenth_gym_python  # experiments/peers/
from peers.f1tenth_map import occupancy, write_map

from f1exp.config import REPO_ROOT, group_option
from f1exp.envs.factory import build_lidar
from f1exp.machine import load_average, machine_line
from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.raycast import RayCaster
from f1exp.sim.scene import RayScene

SPIELBERG = (
    REPO_ROOT.parent / "shared" / "tracks" / "f1tenth_racetracks" / "Spielberg_centerline.csv"
)
SCAN_REPEATS = 7  # timing runs per scan measurement (median reported)
SCAN_POSES = 40  # poses along the centerline per run
MAP_RESOLUTION = 0.05  # m per pixel, the f1tenth maps' usual resolution
CENTERLINE_DS = 0.02  # m between the centerline samples the peer's pure pursuit follows


class Clock:
    """Accumulates CPU time (this process) and wall time over timed sections."""

    def __init__(self) -> None:
        self.cpu = self.wall = 0.0

    def __enter__(self) -> Clock:
        self._c, self._w = time.process_time(), time.perf_counter()
        return self

    def __exit__(self, *exc) -> None:
        self.cpu += time.process_time() - self._c
        self.wall += time.perf_counter() - self._w


def machine(load_before: tuple[float, float, float]) -> str:
    return f"{machine_line(load_before)}; mujoco {mujoco.__version__}"


def tracks(names: list[str]) -> dict:
    out = {}
    for name in names:
        if name == "oval":
            out[name] = instantiate(group_option("track", "oval"))
        elif name == "spielberg":
            if not SPIELBERG.is_file():
                print(f"note: Spielberg skipped, {SPIELBERG} is absent (GPL data, not in the repo)")
                continue
            cfg = group_option("track", "csv")
            cfg.path = str(SPIELBERG)
            out[name] = instantiate(cfg)
        else:
            raise SystemExit(f"--tracks: unknown track {name!r} (oval, spielberg)")
    return out


def pursuit(track, pose, s_hint, lookahead: float, wheelbase: float) -> tuple[float, float]:
    """Pure pursuit of the centerline point `lookahead` metres ahead: (steer, s)."""
    s, _, _ = track.project(pose[:2], hint=s_hint)
    tx, ty, _ = track.pose_at((float(s) + lookahead) % track.length)
    alpha = math.atan2(ty - pose[1], tx - pose[0]) - pose[2]
    return math.atan2(2.0 * wheelbase * math.sin(alpha), lookahead), float(s)


def median_ms(call, poses) -> float:
    """Median over SCAN_REPEATS runs of the CPU time per call, ms."""
    runs = []
    for _ in range(SCAN_REPEATS):
        t = time.process_time()
        for p in poses:
            call(p)
        runs.append((time.process_time() - t) / len(poses))
    return 1e3 * statistics.median(runs)


def centerline_poses(track, count: int) -> np.ndarray:
    return np.array([track.pose_at(s) for s in np.linspace(0, track.length, count, endpoint=False)])


def sim_config(backend: str):
    """conf/sim/<name>.yaml for a backend `name` or `name:caster` (sim.lidar_caster=caster)."""
    name, _, caster = backend.partition(":")
    cfg = group_option("sim", name)
    if caster:
        cfg.lidar_caster = caster
    return cfg, [f"sim={name}"] + ([f"sim.lidar_caster={caster}"] if caster else [])


def bench_backend(name: str, track, vehicle, lidar: LidarSensor, args) -> dict:
    cfg, _ = sim_config(name)
    sim = instantiate(cfg)(track=track, vehicle=vehicle, lidar=lidar)
    physics_dt = float(cfg.get("timestep", cfg.get("dt")))
    substeps = round(sim.control_dt / physics_dt)
    sim.scan()  # outside the timing: a compiled caster loads on its first call
    total, physics, resets = Clock(), Clock(), 0
    with total:
        state = sim.reset(track.pose_at(0.0))
    s = 0.0
    for _ in range(args.steps):
        steer, s = pursuit(track, state.pose, s, args.lookahead, vehicle.wheelbase)
        with total:
            with physics:
                state = sim.step(steer, args.speed)
            sim.scan()
            if sim.collision:
                state, s, resets = sim.reset(track.pose_at(0.0)), 0.0, resets + 1
    poses = centerline_poses(track, SCAN_POSES)
    scan_ms = median_ms(lambda p: (sim.reset(p), sim.scan()), poses) - median_ms(sim.reset, poses)
    sim.close()
    return {
        "cpu steps/s": args.steps / total.cpu,
        "wall steps/s": args.steps / total.wall,
        "scan ms": scan_ms,
        "physics step us": 1e6 * physics.cpu / (args.steps * substeps),
        "substeps": substeps,
        "resets": resets,
    }


def bench_rays(track, lidar: LidarSensor, args) -> list[tuple]:
    cfg = group_option("sim", "mujoco")
    rows = []
    poses = centerline_poses(track, SCAN_POSES)
    for geoms in args.ray_geoms:
        spec = instantiate(cfg.walls, ray_geoms=geoms)
        t = time.perf_counter()
        scene = RayScene([track.left_wall, track.right_wall], spec)
        build = time.perf_counter() - t
        for near in (None, cfg.lidar_near_range):
            caster = RayCaster(scene.model, scene.data, lidar, cfg.lidar_height, near)
            rows.append((geoms, scene.model.ngeom, near, median_ms(caster.cast, poses), build))
    return rows


def env_overrides(name: str, args) -> list[str]:
    rate = [f"sim.control_dt={args.control_dt}"] if args.control_dt else []
    track = ["track=oval"]
    if args.env_track == "spielberg":
        track = ["track=csv", f"track.path={SPIELBERG}"]
    return [*sim_config(name)[1], *track, "env.lidar.noise_std=0.0", *rate]


class OneCar:
    """The full RaceEnv driven by pure pursuit along the centerline at --speed (the steering
    computed outside the timing), a crash resetting inside it; `run(steps, clock)` times them."""

    def __init__(self, name: str, args) -> None:
        import f1exp

        self.env = f1exp.make_env(*env_overrides(name, args))
        self.args, self.scaler = args, self.env.unwrapped.actions
        self.wheelbase = float(instantiate(group_option("vehicle", "f1tenth")).wheelbase)
        self.env.reset(seed=0)
        self.env.step(np.zeros(2, np.float32))  # untimed: compiled code loads on its first calls
        _, self.info = self.env.reset(seed=0)
        self.s = 0.0

    def run(self, steps: int, clock: Clock) -> None:
        env, args, scaler = self.env, self.args, self.scaler
        speed = 2.0 * (args.speed - scaler.v_min) / (scaler.v_max - scaler.v_min) - 1.0
        for _ in range(steps):
            steer, self.s = pursuit(
                env.unwrapped.track, self.info["pose"], self.s, args.lookahead, self.wheelbase
            )
            action = np.array([steer / scaler.steer_max, speed], np.float32)
            with clock:
                _, _, terminated, truncated, self.info = env.step(action)
                if terminated or truncated:
                    _, self.info = env.reset()
            if terminated or truncated:
                self.s = 0.0

    def close(self) -> None:
        self.env.close()


class Race:
    """--cars cars in make_parallel_env, each under OneCar's pure pursuit (its steering computed
    outside the timing); any car's crash resets the race inside the timing."""

    def __init__(self, name: str, args) -> None:
        import f1exp

        self.env = f1exp.make_parallel_env(*env_overrides(name, args), f"race.cars={args.cars}")
        self.args = args
        self.wheelbase = float(instantiate(group_option("vehicle", "f1tenth")).wheelbase)
        self.seats = dict(zip(self.env.possible_agents, self.env.seats, strict=True))
        self.env.reset(seed=0)
        self.env.step({a: np.zeros(2, np.float32) for a in self.seats})  # untimed, as OneCar's
        _, self.infos = self.env.reset(seed=0)
        self.hints = {a: None for a in self.seats}

    def run(self, steps: int, clock: Clock) -> None:
        env, args = self.env, self.args
        for _ in range(steps):
            actions = {}
            for agent, seat in self.seats.items():
                steer, self.hints[agent] = pursuit(
                    seat.track, self.infos[agent]["pose"], self.hints[agent], args.lookahead,
                    self.wheelbase,
                )  # fmt: skip
                lo, hi = seat.actions.v_min, seat.actions.v_max
                speed = 2.0 * (args.speed - lo) / (hi - lo) - 1.0
                actions[agent] = np.array([steer / seat.actions.steer_max, speed], np.float32)
            with clock:
                _, _, terminated, truncated, self.infos = env.step(actions)
                ended = any(terminated.values()) or any(truncated.values())
                if ended:
                    _, self.infos = env.reset()
            if ended:
                self.hints = {a: None for a in self.seats}

    def close(self) -> None:
        self.env.close()


def bench_env(name: str, args, workers: int = 1) -> tuple[float | None, float]:
    """(cpu, wall) control steps/s of OneCar over --steps steps (of `workers` processes)."""
    if workers > 1:
        return None, bench_workers(env_overrides(name, args), args, workers)
    return timed(OneCar(name, args), args.steps)


def bench_race(name: str, args) -> tuple[float, float]:
    """(cpu, wall) control steps/s of Race over --steps steps."""
    return timed(Race(name, args), args.steps)


def timed(driver, steps: int) -> tuple[float, float]:
    clock = Clock()
    driver.run(steps, clock)
    driver.close()
    return steps / clock.cpu, steps / clock.wall


def race_by_chunks(name: str, args) -> float:
    """Two cars' wall speed over one car's, both envs built once and stepped in alternating
    chunks of --chunk steps (--chunks of each, the first of each untimed): both see the same
    host speed, which drifts on a shared VM between the rounds of the table."""
    one, race = OneCar(name, args), Race(name, args)
    one_clock, race_clock = Clock(), Clock()
    for k in range(args.chunks + 1):
        first = k == 0  # pages in both envs' code paths
        one.run(args.chunk, Clock() if first else one_clock)
        race.run(args.chunk, Clock() if first else race_clock)
    one.close()
    race.close()
    return one_clock.wall / race_clock.wall  # equal step counts: the speeds' ratio


def grid_poses(args) -> np.ndarray:
    """The race grid's start poses (cars x 3) on the --env track: f1tenth_gym starts there."""
    import f1exp

    env = f1exp.make_parallel_env(*env_overrides("single_track", args), f"race.cars={args.cars}")
    _, infos = env.reset(seed=0)
    env.close()
    return np.array([infos[a]["pose"] for a in env.possible_agents])


def bench_workers(overrides: list[str], args, workers: int) -> float:
    """Env steps per wall second of `workers` envs in worker processes (autoreset inside)."""
    from f1exp.config import compose
    from f1exp.envs.vector import make_vector_env

    envs = make_vector_env(compose(overrides), workers, "process")
    rng = np.random.default_rng(0)
    envs.reset(seed=0)
    action = np.zeros((workers, 2), np.float32)
    envs.step(action)  # the workers' first step pages in their code
    clock = Clock()
    for _ in range(args.steps // workers):
        action = 0.8 * action + 0.2 * rng.uniform(-1, 1, action.shape).astype(np.float32)
        with clock:
            envs.step(action)
    envs.close()
    return workers * (args.steps // workers) / clock.wall


def main() -> None:
    load_before = load_average()
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--backends", nargs="+", default=["mujoco", "single_track"], help="conf/sim/<name>.yaml"
    )
    parser.add_argument("--tracks", nargs="+", default=["oval", "spielberg"])
    parser.add_argument("--steps", type=int, default=2000, help="control steps per run")
    parser.add_argument("--speed", type=float, default=4.0, help="m/s, pure-pursuit target")
    parser.add_argument("--lookahead", type=float, default=1.0, help="m, pure pursuit")
    parser.add_argument("--ray-geoms", nargs="*", default=["mesh", "box"])
    parser.add_argument("--env", action="store_true", help="also time f1exp.make_env")
    parser.add_argument(
        "--env-track", choices=["spielberg", "oval"], default="spielberg", help="--env: its track"
    )
    parser.add_argument("--workers", nargs="+", type=int, default=[1], help="--env: env processes")
    parser.add_argument("--repeats", type=int, default=5, help="--env: runs per figure (median)")
    parser.add_argument(
        "--control-dt", type=float, default=None, help="--env: sim.control_dt (s), all backends"
    )
    parser.add_argument(
        "--cars", type=int, default=1, help="--env: also N cars racing (make_parallel_env)"
    )
    parser.add_argument(
        "--chunks", type=int, default=50, help="--cars: alternated chunks per env (0: none)"
    )
    parser.add_argument("--chunk", type=int, default=200, help="--cars: control steps per chunk")
    parser.add_argument(
        "--peer", choices=["f1tenth_gym", "none"], default="f1tenth_gym", help="--env: run beside"
    )
    parser.add_argument(
        "--f1tenth-gym-source",
        default=SOURCE,
        help="git+URL@ref, or a local git directory or checkout PATH[@ref] (ref: branch or tag)",
    )
    args = parser.parse_args()
    if args.cars > 1 and 1 not in args.workers:
        parser.error("--cars compares with one car in one process: --workers must include 1")
    if args.env_track == "spielberg" and not SPIELBERG.is_file():
        print(f"note: --env runs on the oval: {SPIELBERG} is absent (GPL data, not in the repo)")
        args.env_track = "oval"

    env_cfg = group_option("env", "default")
    env_cfg.lidar.noise_std = 0.0
    lidar = build_lidar(env_cfg)
    vehicle = instantiate(group_option("vehicle", "f1tenth"))
    print(f"LiDAR: {lidar.beams} beams, fov {lidar.fov} rad, max range {lidar.max_range} m")
    print("steps/s: control steps (step + scan) per CPU second / per wall second; scan and")
    print("physics step: CPU time\n")
    chosen = tracks(args.tracks)
    head = ("track", "backend", "cpu st/s", "wall st/s", "scan ms", "phys us", "substeps", "resets")
    print("{:10} {:19} {:>9} {:>9} {:>8} {:>8} {:>8} {:>6}".format(*head))
    for tname, track in chosen.items():
        for b in args.backends:
            r = bench_backend(b, track, vehicle, lidar, args)
            print(
                f"{tname:10} {b:19} {r['cpu steps/s']:9.0f} {r['wall steps/s']:9.0f} "
                f"{r['scan ms']:8.3f} {r['physics step us']:8.1f} {r['substeps']:8d} "
                f"{r['resets']:6d}"
            )
    if args.ray_geoms:
        head = ("track", "ray geoms", "ngeom", "near m", "scan ms", "build s")
        print("\n{:10} {:9} {:>6} {:>6} {:>8} {:>8}".format(*head))
        for tname, track in chosen.items():
            for geoms, ngeom, near, ms, build in bench_rays(track, lidar, args):
                print(f"{tname:10} {geoms:9} {ngeom:6d} {str(near):>6} {ms:8.3f} {build:8.2f}")
    if args.env:
        print_env_table(args, vehicle, lidar)
    print(machine(load_before))  # after the runs: the load average before and after them


def start_peer(args, track, vehicle, control_dt: float, folder: Path, agents: int = 1):
    """The f1tenth_gym driver with `agents` cars on `track`'s walls, or None with the reason
    printed."""
    substeps = control_dt / 0.01
    if not math.isclose(substeps, round(substeps)):
        print(f"f1tenth_gym: not run: control_dt {control_dt} s is no multiple of its 0.01 s")
        return None
    try:
        python, installed = f1tenth_gym_python(args.f1tenth_gym_source)
    except (OSError, RuntimeError, subprocess.SubprocessError) as e:
        print(f"f1tenth_gym: not run, no install from {args.f1tenth_gym_source}: {e}")
        return None
    # Its map: our walls rasterised; its pure pursuit: our centerline, sampled
    folder.mkdir(parents=True, exist_ok=True)
    image, origin = occupancy([track.left_wall, track.right_wall], MAP_RESOLUTION)
    write_map(folder / "track", image, origin, MAP_RESOLUTION)
    n = math.ceil(track.length / CENTERLINE_DS)
    s = np.linspace(0.0, track.length, n, endpoint=False)
    starts = grid_poses(args) if agents > 1 else track.pose_at(0.0)[None]
    line = {"xy": track.pose_at(s)[:, :2], "ds": track.length / n, "starts": starts}
    np.savez(folder / "centerline.npz", **line)
    wheelbase = float(vehicle.wheelbase)
    try:
        return F1tenthGym(python, installed, folder, control_dt, args, wheelbase, agents)
    except (OSError, RuntimeError) as e:
        print(f"f1tenth_gym: not run: {e}")
        return None


def scan_check(peer: F1tenthGym, track, vehicle, lidar: LidarSensor) -> str:
    """f1tenth_gym's scan at the start pose against our exact one (sim=single_track's caster)."""
    backend = instantiate(group_option("sim", "single_track"))
    sim = backend(track=track, vehicle=vehicle, lidar=lidar)
    pose = track.pose_at(0.0)
    sim.reset(pose)
    ours = np.asarray(sim.scan())
    sim.close()
    sensor = pose + lidar.offset * np.array([math.cos(pose[2]), math.sin(pose[2]), 0.0])
    diff = np.array(peer.ask({"scan": sensor.tolist()})["ranges"]) - ours
    size = np.abs(diff)
    w, h = peer.info["map px"]
    return (
        f"map check ({w} x {h} px at {MAP_RESOLUTION} m/px): f1tenth_gym's scan at the start pose"
        f" - ours, over {len(diff)} beams: median {np.median(diff):+.3f} m, median |diff| "
        f"{np.median(size):.3f} m, 95th percentile |diff| {np.percentile(size, 95):.3f} m"
    )


def print_env_table(args, vehicle, lidar: LidarSensor) -> None:
    """Medians over --repeats interleaved runs; ratios to the first backend and f1tenth_gym."""
    from f1exp.config import compose

    control_dt = float(compose(env_overrides(args.backends[0], args)).sim.control_dt)
    substeps = round(control_dt / 0.01)
    print(
        f"\nenv ({args.env_track}, pure pursuit at {args.speed} m/s, lookahead {args.lookahead} "
        f"m), control_dt {control_dt} s; medians of {args.repeats} interleaved runs of "
        f"{args.steps} control steps.\nOne control step: make_env = one env.step (the backend's "
        f"physics for {control_dt} s, one {lidar.beams}-beam scan)"
    )
    if args.peer == "f1tenth_gym":
        print(
            f"f1tenth_gym = {substeps} env.step calls ({substeps} RK4 steps of 0.01 s, each with "
            f"a {lidar.beams}-beam scan)"
        )
    runs = {(b, w): [] for w in args.workers for b in args.backends}
    race_runs = {b: [] for b in args.backends} if args.cars > 1 else {}
    gym_runs, gym_race_runs, peer, peer_race = [], [], None, None
    with tempfile.TemporaryDirectory() as folder:
        if args.peer == "f1tenth_gym":
            track = tracks([args.env_track])[args.env_track]
            peer = start_peer(args, track, vehicle, control_dt, Path(folder, "one"))
            if peer and race_runs:
                where = Path(folder, "race")
                peer_race = start_peer(args, track, vehicle, control_dt, where, args.cars)
        if peer:
            print(scan_check(peer, track, vehicle, lidar))
        for _ in range(args.repeats):
            for b, w in runs:
                runs[(b, w)].append(bench_env(b, args, w))
            for b in race_runs:
                race_runs[b].append(bench_race(b, args))
            for driver, out in ((peer, gym_runs), (peer_race, gym_race_runs)):
                if driver:
                    r = driver.ask({"steps": args.steps})
                    out.append((args.steps / r["cpu"], args.steps / r["wall"], r["resets"]))
        for driver in (peer, peer_race):
            if driver:
                driver.close()
    gym = tuple(statistics.median(x[i] for x in gym_runs) for i in (0, 1)) if gym_runs else None
    head = ["backend", "workers", "cpu st/s", "wall st/s", "wall min-max", "x first"]
    form = "{:32} {:>7} {:>9} {:>9} {:>13} {:>8}" + (" {:>9} {:>10}" if gym_runs else "")
    print(form.format(*head, *(["x f1t cpu", "x f1t wall"] if gym_runs else [])))

    def row(name: str, workers: int, cpu: list, wall: list, base: float, gym) -> None:
        med, cpu_med = statistics.median(wall), statistics.median(cpu) if cpu else None
        cells = [name, workers, f"{cpu_med:.0f}" if cpu else "-", f"{med:.0f}"]  # workers: no CPU
        cells += [f"{min(wall):.0f}-{max(wall):.0f}", f"{med / base:.2f}"]
        if gym:
            cells += [f"{cpu_med / gym[0]:.2f}" if cpu else "-", f"{med / gym[1]:.2f}"]
        print(form.format(*cells))

    first, one_car = None, {}
    for workers in args.workers:
        base = None
        for b in args.backends:
            cpu = [c for c, _ in runs[(b, workers)] if c is not None]
            wall = [w for _, w in runs[(b, workers)]]
            base = base or statistics.median(wall)
            first = first or base
            if workers == 1:  # the race's baseline: one car, one process
                one_car[b] = statistics.median(wall)
            row("make_env sim=" + b, workers, cpu, wall, base, gym)
    if gym_runs:
        cpu, wall, resets = zip(*gym_runs, strict=True)
        row(f"f1tenth_gym {peer.installed['f1tenth_gym'][:7]}", 1, cpu, wall, first, gym)
        info = peer.info
        print(
            f"f1tenth_gym {peer.installed['f1tenth_gym']} (from {args.f1tenth_gym_source}), gym "
            f"{info['gym']}, numpy {info['numpy']}, numba {info['numba']}, python "
            f"{info['python']}; resets in its runs: {list(resets)}"
        )
    if not race_runs:
        return
    # N cars: "x 1 car" against the same simulator's one-car figure above (wall), "x f1t"
    # against f1tenth_gym with the same number of cars
    gym_race = None
    if gym_race_runs:
        gym_race = tuple(statistics.median(x[i] for x in gym_race_runs) for i in (0, 1))
    print(f"\n{args.cars} cars racing (one control step advances every car), same rounds:")
    head = ["backend", "cars", *head[2:5], "x 1 car", "x f1t cpu", "x f1t wall"]
    form = "{:32} {:>7} {:>9} {:>9} {:>13} {:>8}" + (" {:>9} {:>10}" if gym_race else "")
    print(form.format(*head))
    for b, results in race_runs.items():
        cpu, wall = zip(*results, strict=True)
        row(f"make_parallel_env sim={b}", args.cars, cpu, wall, one_car[b], gym_race)
    if gym_race_runs:
        cpu, wall, resets = zip(*gym_race_runs, strict=True)
        name = f"f1tenth_gym num_agents={args.cars}"
        row(name, args.cars, cpu, wall, gym[1], gym_race)
        print(f"f1tenth_gym {args.cars} cars: resets in its runs: {list(resets)}")
    # Each round times one car and then the race back to back: the median of the rounds' own
    # ratios holds when the host's speed drifts between rounds, which the medians' ratio does not.
    paired = {
        b: statistics.median(r[1] / o[1] for r, o in zip(results, runs[(b, 1)], strict=True))
        for b, results in race_runs.items()
    }
    print(f"x 1 car, round by round (median of each round's {args.cars}-car / 1-car wall ratio): "
          + ", ".join(f"sim={b} {v:.2f}" for b, v in paired.items()))  # fmt: skip
    if args.chunks > 0:
        chunked = {b: race_by_chunks(b, args) for b in race_runs}
        print(f"x 1 car, chunk by chunk ({args.chunks} chunks of {args.chunk} control steps of "
              f"each env, alternated, after the rounds): "
              + ", ".join(f"sim={b} {v:.2f}" for b, v in chunked.items()))  # fmt: skip


if __name__ == "__main__":
    main()
