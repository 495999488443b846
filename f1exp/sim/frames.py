"""Video frames of a car on its track: a view that follows the car or shows the whole track, the
path driven so far, the LiDAR, and a few lines of text (lap, lap time, speed) in a corner.

Cheap per frame, since a 60 s lap at 25 Hz is 1,500 of them: the road is rasterised once per
track (the follow view's once at its scale for the whole track, then cropped around the car),
the path is painted onto that picture as it grows (never redrawn), and each frame only copies
its window and draws the car, its rays and the text on top. Text is drawn by pillow's built-in
font, on the text box alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from f1exp.sim.render import CAR, HIT, OFF_ROAD, PATH, RAY, ROAD, WALL, _dots, _fill, _lines, _View

VIEWS = ("follow", "track")
TEXT = (255, 255, 255)
TEXT_SHADE = 0.45  # the text box darkens what lies beneath it to this fraction
TEXT_PAD = 0.3  # text box padding, in font heights


@dataclass(frozen=True)
class FrameStyle:
    """What a frame shows and how big it is (conf/eval/default.yaml: eval.video_*)."""

    width: int = 640  # px
    height: int = 480  # px
    view: str = "follow"  # follow: a window centred on the car; track: the whole track
    window: float = 20.0  # m across the follow view's width (its height by the aspect)
    margin_px: int = 10  # border around the track in the track view
    ray_stride: int = 20  # every n-th LiDAR beam drawn as a ray (0: no rays, hits only)
    font_px: int = 18  # text height

    def __post_init__(self) -> None:
        if self.view not in VIEWS:
            raise ValueError(f"eval.video_view must be one of {VIEWS}, got {self.view!r}")
        for key, value in (("video_width", self.width), ("video_height", self.height)):
            if value < 16 or value % 2:  # H.264's 4:2:0 colour needs even sizes
                raise ValueError(f"eval.{key} must be an even number of pixels >= 16, got {value}")
        if not self.window > 0:
            raise ValueError(f"eval.video_window must be > 0 m, got {self.window}")
        if self.margin_px < 0 or self.ray_stride < 0 or self.font_px < 1:
            raise ValueError(
                "eval.video_margin_px and eval.video_rays must be >= 0 and eval.video_font_px "
                f">= 1, got {self.margin_px}, {self.ray_stride}, {self.font_px}"
            )

    @classmethod
    def from_config(cls, ev) -> FrameStyle:
        """From the eval node (cfg.eval)."""
        return cls(
            width=int(ev.video_width),
            height=int(ev.video_height),
            view=str(ev.video_view),
            window=float(ev.video_window),
            margin_px=int(ev.video_margin_px),
            ray_stride=int(ev.video_rays),
            font_px=int(ev.video_font_px),
        )


def lap_lines(lap: int, lap_times, time: float, speed: float, laps: int | None = None) -> list:
    """The text of a frame: the lap being driven and its time so far, the last lap's, the speed."""
    current = time - sum(lap_times)  # the lap counter starts the first lap at the reset
    shown = f"{lap + 1}" if laps is None else f"{min(lap + 1, laps)}/{laps}"  # the last: done
    lines = [f"lap {shown}  {current:5.1f} s"]
    if lap_times:
        lines.append(f"last lap {lap_times[-1]:.2f} s")
    lines.append(f"{speed:4.1f} m/s")
    return lines


class FrameDrawer:
    """Frames of one env's episodes in a `FrameStyle`; keeps the road picture of the last track
    and the path painted so far (a new trajectory list, a new episode, starts a clean one)."""

    def __init__(self, style: FrameStyle | None = None) -> None:
        self.style = style or FrameStyle()
        self._font = None
        self._track = None
        self._road: np.ndarray | None = None
        self._canvas: np.ndarray | None = None
        self._trail_of = None  # the trajectory list painted onto the canvas
        self._painted = 0  # its points painted so far

    def frame(
        self,
        track,
        pose,
        footprint,
        trajectory=(),
        scan=None,
        lidar=None,
        lines=(),
        others=(),
    ) -> np.ndarray:
        """(height, width, 3) uint8: the car at `pose` [x, y, yaw] drawn as `footprint`, the
        path `trajectory` (a list of (x, y) that grows by the step: pass the same list for
        the whole episode), the hits of `scan` (m, measured by `lidar`), `lines` of text and
        the other cars on the track, `others`: (pose, colour) pairs, the same footprint."""
        if track is not self._track:
            self._track, self._road = track, self._rasterise(track)
            self._trail_of = None
        if trajectory is not self._trail_of or len(trajectory) < self._painted:
            self._canvas, self._trail_of, self._painted = self._road.copy(), trajectory, 0
        self._paint_trail(trajectory)
        pose = np.asarray(pose, dtype=np.float64)
        img, to_px = self._window(pose)
        if scan is not None and lidar is not None:
            self._draw_lidar(img, to_px, pose, np.asarray(scan, dtype=np.float64), lidar)
        for other, color in others:
            _fill_box(img, to_px(footprint.corners(np.asarray(other, np.float64))), color)
        corners = to_px(footprint.corners(pose))
        _fill_box(img, corners, CAR)
        if lines:
            self._text(img, list(lines))
        return img

    def cars_frame(self, track, poses, footprint, colors, follow: int = 0, lines=()) -> np.ndarray:
        """(height, width, 3) uint8: several cars, car k at poses[k] in colors[k], no paths and
        no LiDAR; the follow view centred on car `follow` (a race's leader): f1exp-race's
        videos. `frame` draws one car's view (its path and LiDAR), other cars as boxes."""
        if track is not self._track:
            self._track, self._road = track, self._rasterise(track)
        self._trail_of = None  # a later `frame` starts its path on a fresh copy of the road
        self._canvas = self._road  # nothing painted on it: the window below is a copy
        img, to_px = self._window(np.asarray(poses[follow], dtype=np.float64))
        for pose, color in zip(poses, colors, strict=True):
            _fill_box(img, to_px(footprint.corners(np.asarray(pose, np.float64))), color)
        if lines:
            self._text(img, list(lines))
        return img

    # -- the picture under the car -------------------------------------------------------------

    def _rasterise(self, track) -> np.ndarray:
        s = self.style
        if s.view == "track":
            self._view = _View(track.bounds(), s.width, s.height, s.margin_px)
        else:  # the whole track at the window's scale, with half a window all round to crop into
            xmin, ymin, xmax, ymax = track.bounds()
            scale = s.width / s.window
            half_w, half_h = s.width / scale / 2, s.height / scale / 2
            bounds = (xmin - half_w, ymin - half_h, xmax + half_w, ymax + half_h)
            w = math.ceil((bounds[2] - bounds[0]) * scale)
            h = math.ceil((bounds[3] - bounds[1]) * scale)
            self._view = _View(bounds, w, h, 0)
        img = np.empty((self._view.height, self._view.width, 3), dtype=np.uint8)
        img[:] = OFF_ROAD
        walls = [self._view(track.left_wall), self._view(track.right_wall)]
        _fill(img, walls, ROAD)
        for wall in walls:
            _lines(img, wall, np.roll(wall, -1, axis=0), WALL, radius=1)
        return img

    def _paint_trail(self, trajectory) -> None:
        n = len(trajectory)
        if n - self._painted < 1 or n < 2:
            return
        start = max(self._painted - 1, 0)
        px = self._view(np.asarray(trajectory[start:n], dtype=np.float64))
        _lines(self._canvas, px[:-1], px[1:], PATH, radius=1)
        self._painted = n

    def _window(self, pose: np.ndarray):
        """This frame's picture (a copy) and the world-to-its-pixels map."""
        s = self.style
        if s.view == "track":
            return self._canvas.copy(), self._view
        cx, cy = self._view(pose[:2])
        rows, cols = self._canvas.shape[:2]
        c0 = int(np.clip(round(cx - s.width / 2), 0, cols - s.width))
        r0 = int(np.clip(round(cy - s.height / 2), 0, rows - s.height))
        img = self._canvas[r0 : r0 + s.height, c0 : c0 + s.width].copy()
        offset = np.array([c0, r0], dtype=np.float64)
        return img, lambda xy: self._view(xy) - offset

    def _draw_lidar(self, img, to_px, pose, ranges, lidar) -> None:
        c, s = math.cos(pose[2]), math.sin(pose[2])
        origin = pose[:2] + lidar.offset * np.array([c, s])
        angles = pose[2] + lidar.angles()
        ends = origin + ranges[:, None] * np.stack([np.cos(angles), np.sin(angles)], axis=1)
        if self.style.ray_stride > 0:
            sel = np.arange(0, len(ranges), self.style.ray_stride)
            _lines(img, np.repeat(to_px(origin)[None], len(sel), 0), to_px(ends[sel]), RAY, 0)
        _dots(img, to_px(ends[ranges < lidar.max_range]), HIT, radius=1)

    # -- text ------------------------------------------------------------------------------------

    def _text(self, img: np.ndarray, lines: list[str]) -> None:
        from PIL import Image, ImageDraw, ImageFont

        if self._font is None:
            self._font = ImageFont.load_default(size=self.style.font_px)
        size = self.style.font_px
        pad = max(1, round(TEXT_PAD * size))
        widths = [self._font.getlength(line) for line in lines]
        w = min(img.shape[1], math.ceil(max(widths)) + 2 * pad)
        h = min(img.shape[0], len(lines) * size + (len(lines) + 1) * pad)
        box = img[:h, :w]
        box[:] = (box * TEXT_SHADE).astype(np.uint8)
        picture = Image.fromarray(box)
        draw = ImageDraw.Draw(picture)
        for k, line in enumerate(lines):
            draw.text((pad, pad + k * (size + pad)), line, fill=TEXT, font=self._font)
        box[:] = np.asarray(picture)


def _fill_box(img: np.ndarray, corners_px: np.ndarray, color) -> None:
    """Fill a small polygon by scanning only its bounding box (not the whole frame)."""
    h, w = img.shape[:2]
    lo = np.clip(np.floor(corners_px.min(axis=0)).astype(int), 0, [w, h])
    hi = np.clip(np.ceil(corners_px.max(axis=0)).astype(int) + 1, 0, [w, h])
    if (hi > lo).all():
        _fill(img[lo[1] : hi[1], lo[0] : hi[0]], [corners_px - lo], color)


def palette_colors() -> np.ndarray:
    """(n <= 256, 3) uint8: every colour a frame is drawn in, their blends and a grey ramp, so
    that a GIF can use one palette for all its frames (no flicker, no per-frame quantising)."""
    from f1exp.sim.render import CAR_COLORS, SPEED_RAMP

    named = [OFF_ROAD, ROAD, WALL, CAR, RAY, HIT, PATH, TEXT, *SPEED_RAMP.astype(int).tolist()]
    named += [c for c in CAR_COLORS if c not in named]  # a race's cars
    named += [tuple(int(c * TEXT_SHADE) for c in rgb) for rgb in (OFF_ROAD, ROAD, WALL, PATH)]
    base = np.array(named, dtype=np.float64)
    blends = [
        (1 - t) * base[i] + t * base[j]
        for i in range(len(base))
        for j in range(i + 1, len(base))
        for t in (0.5,)
    ]
    greys = np.repeat(np.linspace(0, 255, 16)[:, None], 3, axis=1)
    colors = np.unique(np.rint(np.vstack([base, blends, greys])).astype(np.uint8), axis=0)
    return colors[:256]
