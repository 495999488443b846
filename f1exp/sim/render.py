"""Headless top-down pictures of a track, the car, its LiDAR and its path (no GPU, no display).

`render_topdown` rasterises in numpy: the road by an even-odd scanline fill between the walls
(drawn once per track and image size, then reused), lines by dense sampling, the car's footprint
as a filled rectangle. `save_trajectory_png` puts that picture under a speed-coloured path with
axes in metres and a colour bar, drawn by matplotlib's Agg canvas (no pyplot, no window).
"""

from __future__ import annotations

import weakref
from pathlib import Path

import numpy as np

from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.scene import Footprint

OFF_ROAD = (40, 92, 48)
ROAD = (105, 105, 105)
WALL = (235, 235, 235)
CAR = (220, 40, 40)
RAY = (250, 210, 80)
HIT = (255, 140, 0)
PATH = (60, 140, 255)
# Speed colours, slow to fast: a short perceptually ordered ramp (dark blue, teal, yellow).
SPEED_RAMP = np.array([[40, 30, 120], [30, 140, 140], [120, 200, 70], [250, 230, 40]], float)


class _View:
    """World (m) to pixel coordinates: the track's bounds fitted into the image, y up."""

    def __init__(self, bounds, width: int, height: int, margin_px: int):
        xmin, ymin, xmax, ymax = (float(b) for b in bounds)
        sx = (width - 2 * margin_px) / max(xmax - xmin, 1e-9)
        sy = (height - 2 * margin_px) / max(ymax - ymin, 1e-9)
        self.scale = min(sx, sy)
        # Centre the drawing in the spare direction.
        self.x0 = xmin - (width / self.scale - (xmax - xmin)) / 2
        self.y0 = ymin - (height / self.scale - (ymax - ymin)) / 2
        self.width, self.height = width, height

    def __call__(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, dtype=np.float64)
        px = (xy[..., 0] - self.x0) * self.scale
        py = self.height - (xy[..., 1] - self.y0) * self.scale
        return np.stack([px, py], axis=-1)

    def extent(self) -> tuple[float, float, float, float]:
        """(left, right, bottom, top) in metres, for matplotlib's imshow."""
        return (
            self.x0,
            self.x0 + self.width / self.scale,
            self.y0,
            self.y0 + self.height / self.scale,
        )


def _fill(img: np.ndarray, polygons_px: list[np.ndarray], color, band: int = 256) -> None:
    """Even-odd fill of closed pixel polygons, sampled at pixel centres. Rows go in bands of
    `band`, each against only the edges that reach it: a circuit's walls (thousands of edges)
    over a picture thousands of rows high would otherwise cost edges x rows."""
    h, w = img.shape[:2]
    a = np.vstack(polygons_px)
    b = np.vstack([np.roll(p, -1, axis=0) for p in polygons_px])
    low, high = np.minimum(a[:, 1], b[:, 1]), np.maximum(a[:, 1], b[:, 1])
    for top in range(0, h, band):
        rows = np.arange(top, min(top + band, h)) + 0.5
        reach = (high >= rows[0]) & (low <= rows[-1])
        if not reach.any():
            continue
        ea, eb = a[reach], b[reach]
        crosses = (ea[:, 1:2] <= rows) != (eb[:, 1:2] <= rows)  # (edges, rows)
        e, r = np.nonzero(crosses)
        t = (rows[r] - ea[e, 1]) / (eb[e, 1] - ea[e, 1])
        x = ea[e, 0] + t * (eb[e, 0] - ea[e, 0])
        col = np.clip(np.ceil(x - 0.5), 0, w).astype(np.int64)  # first pixel centre right of x
        n = len(rows)
        toggles = np.bincount(r * (w + 1) + col, minlength=n * (w + 1)).reshape(n, w + 1)
        inside = np.cumsum(toggles, axis=1)[:, :w] % 2 == 1
        img[top : top + n][inside] = color


def _dots(img: np.ndarray, pts_px: np.ndarray, colors, radius: int) -> None:
    """Discs at pixel points; colors: one RGB, or one per point (N, 3)."""
    h, w = img.shape[:2]
    centre = np.rint(np.asarray(pts_px).reshape(-1, 2)).astype(np.int64)
    offsets = np.arange(-radius, radius + 1)
    dx, dy = np.meshgrid(offsets, offsets)
    disc = dx**2 + dy**2 <= radius**2 + radius  # a filled disc (a square for radius <= 1)
    stencil = np.stack([dx[disc], dy[disc]], axis=1)
    pts = (centre[:, None, :] + stencil[None]).reshape(-1, 2)
    ok = (pts[:, 0] >= 0) & (pts[:, 0] < w) & (pts[:, 1] >= 0) & (pts[:, 1] < h)
    colors = np.asarray(colors, dtype=np.uint8)
    if colors.ndim == 2:
        colors = np.repeat(colors, len(stencil), axis=0)[ok]
    img[pts[ok, 1], pts[ok, 0]] = colors


def _lines(img: np.ndarray, a_px: np.ndarray, b_px: np.ndarray, colors, radius: int) -> None:
    """Segments a -> b (K, 2) drawn by samples one pixel apart; colors: one RGB or (K, 3)."""
    a, b = np.asarray(a_px, float).reshape(-1, 2), np.asarray(b_px, float).reshape(-1, 2)
    n = np.ceil(np.hypot(*(b - a).T)).astype(np.int64) + 1
    seg = np.repeat(np.arange(len(a)), n)
    t = (np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)) / np.maximum(np.repeat(n, n) - 1, 1)
    pts = a[seg] + t[:, None] * (b[seg] - a[seg])
    colors = np.asarray(colors, dtype=np.uint8)
    _dots(img, pts, colors[seg] if colors.ndim == 2 else colors, radius)


def speed_colors(speeds: np.ndarray, levels: int = 32) -> np.ndarray:
    """RGB (N, 3) uint8 for speeds, slowest to fastest along SPEED_RAMP, in `levels` steps."""
    v = np.asarray(speeds, dtype=np.float64)
    span = max(float(np.ptp(v)), 1e-9) if len(v) else 1.0
    u = np.round((v - (v.min() if len(v) else 0.0)) / span * (levels - 1)) / (levels - 1)
    pos = u * (len(SPEED_RAMP) - 1)
    i = np.minimum(pos.astype(int), len(SPEED_RAMP) - 2)
    f = (pos - i)[:, None]
    return ((1 - f) * SPEED_RAMP[i] + f * SPEED_RAMP[i + 1]).astype(np.uint8)


# Road and walls drawn once per (track, image size): a rendered episode redraws only the car.
_BACKGROUNDS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _background(track, view: _View, margin_px: int) -> np.ndarray:
    cache = _BACKGROUNDS.setdefault(track, {})
    key = (view.width, view.height, margin_px)
    if key not in cache:
        img = np.empty((view.height, view.width, 3), dtype=np.uint8)
        img[:] = OFF_ROAD
        walls = [view(track.left_wall), view(track.right_wall)]
        _fill(img, walls, ROAD)
        for w in walls:
            _lines(img, w, np.roll(w, -1, axis=0), WALL, radius=1)
        cache[key] = img
    return cache[key].copy()


def render_topdown(
    track,
    pose: np.ndarray | None,
    scan_ranges: np.ndarray | None = None,
    lidar: LidarSensor | None = None,
    trajectory: np.ndarray | None = None,
    width: int = 640,
    height: int = 480,
    *,
    footprint: Footprint | None = None,
    margin_px: int = 10,
    ray_stride: int = 20,
) -> np.ndarray:
    """The whole track seen from above, (height, width, 3) uint8.

    pose: the car's [x, y, yaw] (None: no car), drawn as `footprint` (vehicle.footprint).
    trajectory: (N, 2) positions, or (N, 3) with speed (m/s) in the last column to colour it.
    scan_ranges with lidar: hit points of every beam below max range, and every ray_stride-th
    ray drawn from the sensor. margin_px: border around the track's bounds.
    """
    view = _View(track.bounds(), width, height, margin_px)
    img = _background(track, view, margin_px)
    if trajectory is not None and len(trajectory) > 1:
        tr = np.asarray(trajectory, dtype=np.float64)
        px = view(tr[:, :2])
        colors = speed_colors(tr[:-1, 2]) if tr.shape[1] > 2 else np.array(PATH, np.uint8)
        _lines(img, px[:-1], px[1:], colors, radius=1)
    if pose is None:
        if scan_ranges is not None:
            raise ValueError("render_topdown: scan_ranges needs the pose they were taken from")
        return img
    if footprint is None:
        raise ValueError("render_topdown: a pose needs the car's footprint (vehicle.footprint)")
    pose = np.asarray(pose, dtype=np.float64)
    if scan_ranges is not None:
        if lidar is None:
            raise ValueError("render_topdown: scan_ranges needs the lidar that measured them")
        r = np.asarray(scan_ranges, dtype=np.float64)
        c, s = np.cos(pose[2]), np.sin(pose[2])
        origin = pose[:2] + lidar.offset * np.array([c, s])
        angles = pose[2] + lidar.angles()
        ends = origin + r[:, None] * np.stack([np.cos(angles), np.sin(angles)], axis=1)
        sel = np.arange(0, len(r), ray_stride)
        _lines(img, np.repeat(view(origin)[None], len(sel), 0), view(ends[sel]), RAY, radius=0)
        _dots(img, view(ends[r < lidar.max_range]), HIT, radius=1)
    _fill(img, [view(footprint.corners(pose))], CAR)
    return img


def save_trajectory_png(
    track,
    trajectory_xy: np.ndarray,
    speeds: np.ndarray | None,
    path: str | Path,
    title: str = "",
    *,
    pixels: int = 1000,
    dpi: int = 100,
) -> Path:
    """An evaluation picture: the track, the path coloured by speed, a colour bar, metres on the
    axes. pixels: size of the track raster's longer side."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.collections import LineCollection
    from matplotlib.colors import LinearSegmentedColormap
    from matplotlib.figure import Figure

    xy = np.asarray(trajectory_xy, dtype=np.float64)[:, :2]
    xmin, ymin, xmax, ymax = track.bounds()
    aspect = (ymax - ymin) / max(xmax - xmin, 1e-9)
    w, h = (
        (pixels, max(1, int(pixels * aspect)))
        if aspect <= 1
        else (max(1, int(pixels / aspect)), pixels)
    )
    view = _View(track.bounds(), w, h, margin_px=0)
    background = render_topdown(track, None, width=w, height=h, margin_px=0)
    fig = Figure(figsize=(w / dpi + 2.0, h / dpi + 1.0), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.imshow(background, extent=view.extent(), interpolation="nearest")
    if len(xy) > 1:
        segments = np.stack([xy[:-1], xy[1:]], axis=1)
        if speeds is not None:
            cmap = LinearSegmentedColormap.from_list("speed", SPEED_RAMP / 255.0)
            lines = LineCollection(segments, cmap=cmap, linewidths=2)
            lines.set_array(np.asarray(speeds, dtype=np.float64)[: len(segments)])
            ax.add_collection(lines)
            fig.colorbar(lines, ax=ax, label="speed (m/s)")
        else:
            ax.add_collection(LineCollection(segments, colors=[np.array(PATH) / 255], linewidths=2))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, bbox_inches="tight")
    return out


# One colour per car of a race, in car order (picture and video alike), then repeated.
CAR_COLORS = ((220, 40, 40), (60, 140, 255), (250, 200, 40), (170, 80, 220), (255, 130, 200))


def car_color(k: int) -> tuple[int, int, int]:
    return CAR_COLORS[k % len(CAR_COLORS)]


def save_race_png(
    track, paths: list[np.ndarray], labels: list[str], path: str | Path, title: str = "",
    *, pixels: int = 1000, dpi: int = 100,
) -> Path:  # fmt: skip
    """A race's picture: the track and each car's path (N, 2) in its colour (CAR_COLORS), a
    legend of `labels`, metres on the axes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    xmin, ymin, xmax, ymax = track.bounds()
    aspect = (ymax - ymin) / max(xmax - xmin, 1e-9)
    w, h = (pixels, max(1, int(pixels * aspect))) if aspect <= 1 else (
        max(1, int(pixels / aspect)), pixels)  # fmt: skip
    view = _View(track.bounds(), w, h, margin_px=0)
    background = render_topdown(track, None, width=w, height=h, margin_px=0)
    fig = Figure(figsize=(w / dpi + 2.0, h / dpi + 1.0), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.imshow(background, extent=view.extent(), interpolation="nearest")
    for k, (xy, label) in enumerate(zip(paths, labels, strict=True)):
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        ax.plot(xy[:, 0], xy[:, 1], color=np.array(car_color(k)) / 255, lw=1.5, label=label)
    ax.legend(loc="best", fontsize="small")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, bbox_inches="tight")
    return out
