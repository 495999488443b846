"""A video of every evaluation episode: an MP4 (H.264, imageio's ffmpeg plugin, which ships its
own ffmpeg) and a smaller GIF for a README, both drawn from the env's `render()` frames.

The video plays in simulated real time: a frame every `stride` control steps, stride =
round(control rate / eval.video_fps) (at least 1), written at control rate / stride frames per
second. The GIF takes every `gif_every`-th video frame (the same rule for eval.gif_fps), scaled
by eval.gif_scale, for at most eval.gif_max_seconds from the episode's start, in one palette
fitted to the frames' colours. The MP4 streams to ffmpeg frame by frame; only the small GIF
frames are held until the episode ends.
"""

from __future__ import annotations

import io
import re
from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym
import numpy as np

X264_PRESETS = ("ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow")


@dataclass(frozen=True)
class VideoSettings:
    """conf/eval/default.yaml: eval.video_* and eval.gif_*."""

    fps: float = 25.0
    quality: float = 5.0  # imageio's 1 (worst) .. 10 (best): libx264's crf = 51 (1 - q / 10)
    preset: str = "veryfast"  # libx264's speed/size trade-off
    gif: bool = True
    gif_fps: float = 10.0
    gif_scale: float = 0.5
    gif_max_seconds: float = 30.0
    name: str = "{track}_{episode}"

    def __post_init__(self) -> None:
        for key, value in (("video_fps", self.fps), ("gif_fps", self.gif_fps)):
            if not value > 0:
                raise ValueError(f"eval.{key} must be > 0 frames per second, got {value}")
        if not 1 <= self.quality <= 10:
            raise ValueError(f"eval.video_quality must be in [1, 10], got {self.quality}")
        if self.preset not in X264_PRESETS:
            raise ValueError(
                f"eval.video_preset must be one of {X264_PRESETS}, got {self.preset!r}"
            )
        if not 0 < self.gif_scale <= 1:
            raise ValueError(f"eval.gif_scale must be in (0, 1], got {self.gif_scale}")
        if not self.gif_max_seconds > 0:
            raise ValueError(f"eval.gif_max_seconds must be > 0 s, got {self.gif_max_seconds}")
        try:
            self.name.format(track="t", episode=0)
        except (KeyError, IndexError, ValueError) as err:
            raise ValueError(
                f"eval.video_name may use only {{track}} and {{episode}}, got {self.name!r}"
            ) from err

    @classmethod
    def from_config(cls, ev) -> VideoSettings:
        """From the eval node (cfg.eval)."""
        return cls(
            fps=float(ev.video_fps),
            quality=float(ev.video_quality),
            preset=str(ev.video_preset),
            gif=bool(ev.gif),
            gif_fps=float(ev.gif_fps),
            gif_scale=float(ev.gif_scale),
            gif_max_seconds=float(ev.gif_max_seconds),
            name=str(ev.video_name),
        )

    def stride(self, control_dt: float) -> int:
        """Control steps per video frame."""
        return max(1, round(1.0 / (control_dt * self.fps)))

    def gif_every(self, control_dt: float) -> int:
        """Video frames per GIF frame."""
        return max(1, round(1.0 / (control_dt * self.stride(control_dt) * self.gif_fps)))


class Clip:
    """One episode's frames: streamed into `mp4` (a path, or None for none) and kept, scaled and
    palettised, for the GIF; `finish()` closes the MP4 and returns the GIF's bytes (or None)."""

    def __init__(self, settings: VideoSettings, control_dt: float, mp4: Path | None) -> None:
        self.settings = settings
        self.stride = settings.stride(control_dt)
        self.fps = 1.0 / (control_dt * self.stride)
        self.gif_every = settings.gif_every(control_dt)
        self.gif_frames_max = int(settings.gif_max_seconds * self.fps / self.gif_every) + 1
        self.gif_frame_ms = 1000.0 * self.gif_every / self.fps
        self.frames = 0  # video frames so far
        self._gif: list = []
        self._writer = None
        if mp4 is not None:
            import imageio.v2 as imageio

            mp4.parent.mkdir(parents=True, exist_ok=True)
            self._writer = imageio.get_writer(
                mp4,
                format="FFMPEG",
                fps=self.fps,
                codec="libx264",
                quality=settings.quality,
                ffmpeg_params=["-preset", settings.preset],
                pixelformat="yuv420p",  # what every player decodes
                macro_block_size=2,  # frames are even-sized (FrameStyle checks): never rescaled
            )

    def add(self, frame: np.ndarray) -> None:
        if self._writer is not None:
            self._writer.append_data(frame)
        if (
            self.settings.gif
            and self.frames % self.gif_every == 0
            and len(self._gif) < self.gif_frames_max
        ):
            self._gif.append(_gif_frame(frame, self.settings.gif_scale))
        self.frames += 1

    def finish(self) -> bytes | None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        if not self._gif:
            return None
        out = io.BytesIO()
        first, *rest = self._gif
        # GIF delays are in hundredths of a second; browsers play one under 2/100 s as 1/10 s
        delay = max(20, 10 * round(self.gif_frame_ms / 10))
        first.save(out, format="GIF", save_all=True, append_images=rest, duration=delay, loop=0)
        self._gif = []
        return out.getvalue()


_PALETTE = None


def _gif_frame(frame: np.ndarray, scale: float):
    """The frame scaled by `scale` and mapped onto the frames' palette (no dithering: flat
    colours stay flat, and GIF's frame differencing then keeps the file small)."""
    from PIL import Image

    from f1exp.sim.frames import palette_colors

    global _PALETTE
    if _PALETTE is None:
        colors = palette_colors()
        _PALETTE = Image.new("P", (1, 1))
        _PALETTE.putpalette(colors.ravel().tolist() + [0] * (768 - colors.size))
    picture = Image.fromarray(frame)
    if scale != 1:
        size = (max(1, round(frame.shape[1] * scale)), max(1, round(frame.shape[0] * scale)))
        picture = picture.resize(size, Image.Resampling.BOX)
    return picture.quantize(palette=_PALETTE, dither=Image.Dither.NONE)


def safe_name(text: str) -> str:
    """A file name from a track's name: anything but letters, digits, '.', '-', '_' becomes '_'."""
    return re.sub(r"[^A-Za-z0-9._-]", "_", text)


class EpisodeVideos(gym.Wrapper):
    """Records every episode of an env whose render_mode is rgb_array: the k-th (from 0) as
    `directory / settings.name.format(track=..., episode=k)` + .mp4 and .gif. directory None:
    no files, the GIFs kept in memory instead (`gifs`, one per finished episode, as bytes)."""

    def __init__(self, env: gym.Env, settings: VideoSettings, directory: Path | None) -> None:
        super().__init__(env)
        if env.render_mode != "rgb_array":
            raise ValueError(f"recording needs render_mode='rgb_array', got {env.render_mode!r}")
        self.settings = settings
        self.directory = None if directory is None else Path(directory)
        self.episodes = 0
        self.gifs: list[bytes] = []
        self.paths: list[Path] = []  # every file written
        self._clip: Clip | None = None
        self._stem: Path | None = None
        self._steps = 0

    def reset(self, **kwargs):
        self._finish()
        out = self.env.reset(**kwargs)
        base = self.env.unwrapped
        track = safe_name(str(base.track.name))
        name = self.settings.name.format(track=track, episode=self.episodes)
        self.episodes += 1
        self._stem = None if self.directory is None else self.directory / name
        mp4 = None if self._stem is None else self._file(".mp4")
        self._clip = Clip(self.settings, base.sim.control_dt, mp4)
        self._steps = 0
        self._clip.add(self.env.render())
        return out

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        if self._clip is not None:
            self._steps += 1
            if self._steps % self._clip.stride == 0:
                self._clip.add(self.env.render())
            if terminated or truncated:
                self._finish()
        return obs, reward, terminated, truncated, info

    def close(self) -> None:
        self._finish()
        super().close()

    def _file(self, suffix: str) -> Path:
        return self._stem.with_name(self._stem.name + suffix)  # a '.' in the name stays

    def _finish(self) -> None:
        if self._clip is None:
            return
        if self._stem is not None:
            self.paths.append(self._file(".mp4"))
        gif = self._clip.finish()
        self._clip = None
        if gif is None:
            return
        if self._stem is None:
            self.gifs.append(gif)
        else:
            path = self._file(".gif")
            path.write_bytes(gif)
            self.paths.append(path)


def default_folder(cfg, folder: Path) -> None:
    """eval.video_dir null becomes `folder` (an entry point's run folder), as an absolute path:
    the leaderboard's worker processes write there too."""
    if cfg.eval.video and cfg.eval.video_dir is None:
        cfg.eval.video_dir = str(Path(folder).resolve())


def recorded(env: gym.Env, ev) -> gym.Env:
    """The env, wrapped in EpisodeVideos when the eval node `ev` asks for videos."""
    if not ev.video:
        return env
    if ev.video_dir is None:
        raise ValueError("eval.video=true needs eval.video_dir (f1exp-eval sets the run folder)")
    return EpisodeVideos(env, VideoSettings.from_config(ev), Path(str(ev.video_dir)))


def gif_recorder(env: gym.Env, ev) -> EpisodeVideos:
    """The env recording each episode as a GIF in memory (`.gifs`), drawn as the eval node `ev`
    says: what periodic evaluation logs to TensorBoard."""
    from dataclasses import replace

    return EpisodeVideos(env, replace(VideoSettings.from_config(ev), gif=True), None)
