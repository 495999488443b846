"""A video of a race (eval.video=true in f1exp-race): every car in its colour (the race
picture's, f1exp.sim.render.CAR_COLORS, by driver), the follow view on the leader or the whole
track (eval.video_view), and the standings as text: position, driver, lap. The MP4 and GIF are
written as an evaluation episode's (f1exp.evaluation.video: stride, fps, GIF rules)."""

from __future__ import annotations

from pathlib import Path

from f1exp.envs.race_rules import race_order
from f1exp.evaluation.video import Clip, VideoSettings
from f1exp.sim.frames import FrameDrawer, FrameStyle
from f1exp.sim.render import car_color


class RaceVideo:
    """`on_frame(env)` for run_race: a frame every stride steps; `finish()` writes the files.
    `labels[k]` and `colors[k]`: car k's driver and colour; `laps`: the race's."""

    def __init__(self, ev, stem: Path, labels: list[str], colors: list, laps: int, dt: float):
        self.settings = VideoSettings.from_config(ev)
        self.drawer = FrameDrawer(FrameStyle.from_config(ev))
        self.stem, self.labels, self.colors, self.laps = Path(stem), labels, colors, laps
        self.clip = Clip(self.settings, dt, self.stem.with_name(self.stem.name + ".mp4"))
        self.steps = 0
        self.paths: list[Path] = [self.stem.with_name(self.stem.name + ".mp4")]

    def __call__(self, env) -> None:
        if self.steps % self.clip.stride == 0:
            self.clip.add(self._frame(env))
        self.steps += 1

    def _frame(self, env):
        seats = env.seats
        positions = race_order([seat.laps.progress for seat in seats])
        order = sorted(range(len(seats)), key=lambda k: positions[k])
        lines = [
            f"P{positions[k]} {self.labels[k]}  lap {min(seats[k].laps.laps + 1, self.laps)}"
            f"/{self.laps}"
            for k in order
        ]
        poses = [env.fleet.state(k).pose for k in range(len(seats))]
        footprint = seats[0].footprint
        return self.drawer.cars_frame(env.track, poses, footprint, self.colors, order[0], lines)

    def finish(self) -> list[Path]:
        gif = self.clip.finish()
        if gif is not None:
            path = self.stem.with_name(self.stem.name + ".gif")
            path.write_bytes(gif)
            self.paths.append(path)
        return self.paths


def race_video(ev, folder: Path, name: str, labels, driver_index, laps: int, dt: float):
    """The recorder of one race, or None without eval.video; driver_index[k]: car k's driver
    (its colour)."""
    if not ev.video:
        return None
    colors = [car_color(d) for d in driver_index]
    return RaceVideo(ev, Path(folder) / name, list(labels), colors, laps, dt)
