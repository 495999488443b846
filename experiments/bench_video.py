"""What a video costs per evaluation episode (eval.video=true): frames drawn per second, the MP4's
encoding, the GIF's scaling, palette and writing, and the seconds they add to one episode.

    uv run python experiments/bench_video.py [--steps 1500] [--tracks oval Spielberg]
        [--views follow track] [overrides ...]

One episode of pure pursuit (agent=pure_pursuit, sim=single_track; --steps control steps, 1,500 =
a minute at 25 Hz) is driven first, keeping every step's pose, scan and lap state; the timed
part then draws its frames (f1exp.sim.frames, as the env's render() does) and feeds them to the
MP4 and the GIF as f1exp.evaluation.video does, in the eval.video_* and eval.gif_* settings of
conf/eval/default.yaml (overrides change them: eval.video_fps=12.5). Times are wall-clock in
this process, the closing of each file (ffmpeg finishing, the GIF written) included; ffmpeg runs
in a child process, whose CPU seconds are given apart. Spielberg comes from <repo>/../shared/tracks
(skipped when absent). Not a test.
"""

from __future__ import annotations

import argparse
import io
import resource
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from PIL import Image

from f1exp.agents.build import build_policy
from f1exp.agents.policy import with_pose
from f1exp.config import compose
from f1exp.envs.factory import build_env
from f1exp.evaluation.video import Clip, VideoSettings
from f1exp.machine import load_average, machine_line
from f1exp.sim.frames import FrameDrawer, FrameStyle, lap_lines


def track_overrides(name: str) -> list[str]:
    return ["track=oval"] if name == "oval" else ["track=circuit", f"track.name={name}"]


def drive(cfg, steps: int) -> tuple[object, list[dict]]:
    """(env, one dict per reset and step): pose, scan, the trajectory so far, the text."""
    env = build_env(cfg)
    policy = build_policy(cfg, env.observation_space)
    obs, info = env.reset(seed=0)
    policy.reset()
    states, done = [], False
    while True:
        text = lap_lines(info["lap"], info["lap_times"], info["time"], info["speed"], None)
        states.append({"pose": info["pose"], "scan": info["scan"], "lines": text})
        if done or len(states) > steps:
            break
        obs, _, terminated, truncated, info = env.step(
            policy.act(with_pose(policy, obs, info["pose"]))
        )
        done = terminated or truncated
    return env, states


def children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def record(env, states, style: FrameStyle, settings: VideoSettings, folder: Path) -> dict:
    dt = env.sim.control_dt
    drawer = FrameDrawer(style)
    mp4 = Clip(replace(settings, gif=False), dt, folder / "bench.mp4")
    gif = Clip(settings, dt, None)
    trail: list = []
    draw = encode = palette = 0.0
    cpu_before = children_cpu()
    for k, state in enumerate(states):
        trail.append(tuple(state["pose"][:2]))
        if k % mp4.stride:
            continue
        t0 = time.perf_counter()
        frame = drawer.frame(env.track, state["pose"], env.footprint, trail, state["scan"],
                             env.lidar, state["lines"])  # fmt: skip
        t1 = time.perf_counter()
        mp4.add(frame)
        t2 = time.perf_counter()
        gif.add(frame)
        t3 = time.perf_counter()
        draw, encode, palette = draw + t1 - t0, encode + t2 - t1, palette + t3 - t2
    t0 = time.perf_counter()
    mp4.finish()
    t1 = time.perf_counter()
    data = gif.finish()
    t2 = time.perf_counter()
    frames = mp4.frames
    return {
        "frames": frames,
        "draw_fps": frames / draw,
        "mp4_s": encode + t1 - t0,
        "ffmpeg_cpu_s": children_cpu() - cpu_before,
        "gif_frames": Image.open(io.BytesIO(data)).n_frames if data else 0,
        "gif_s": palette + t2 - t1,
        "total_s": draw + encode + palette + t2 - t0,
        "mp4_mb": (folder / "bench.mp4").stat().st_size / 1e6,
        "gif_mb": len(data) / 1e6 if data else 0.0,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=1500)
    parser.add_argument("--tracks", nargs="+", default=["oval", "Spielberg"])
    parser.add_argument("--views", nargs="+", default=["follow", "track"])
    parser.add_argument("overrides", nargs="*", help="config overrides: eval.video_fps=12.5")
    args = parser.parse_args()
    load_before = load_average()
    common = ["agent=pure_pursuit", "sim=single_track", *args.overrides]
    rows = []
    for name in args.tracks:
        try:
            cfg = compose([*common, *track_overrides(name)])
            env, states = drive(cfg, args.steps)
        except FileNotFoundError as err:
            print(f"note: {name} skipped: {err}")
            continue
        settings = VideoSettings.from_config(cfg.eval)
        for view in args.views:
            style = replace(FrameStyle.from_config(cfg.eval), view=view)
            with tempfile.TemporaryDirectory() as folder:
                rows.append((name, view, len(states) - 1, record(env, states, style, settings,
                                                                 Path(folder))))  # fmt: skip
        env.close()
    head = ("track", "view", "steps", "frames", "draw fps", "MP4 s", "ffmpeg CPU s",
            "GIF frames", "GIF s", "video s/episode", "video fps", "MP4 MB", "GIF MB")  # fmt: skip
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for name, view, steps, r in rows:
        cells = (name, view, steps, r["frames"], f"{r['draw_fps']:.0f}", f"{r['mp4_s']:.2f}",
                 f"{r['ffmpeg_cpu_s']:.2f}", r["gif_frames"], f"{r['gif_s']:.2f}",
                 f"{r['total_s']:.2f}", f"{r['frames'] / r['total_s']:.0f}",
                 f"{r['mp4_mb']:.1f}", f"{r['gif_mb']:.1f}")  # fmt: skip
        print("| " + " | ".join(str(c) for c in cells) + " |")
    size = f"{settings.fps:g} fps, {style.width}x{style.height}, GIF {settings.gif_fps:g} fps"
    print(f"settings: {size} x{settings.gif_scale:g}, window {style.window:g} m")
    print(machine_line(load_before))


if __name__ == "__main__":
    main()
