"""A racing line: a closed path with a target speed at each point, and the lap time it implies.

Read from a TUMFTM raceline file (`<Name>_raceline.csv` of f1tenth_racetracks: `#` comment
lines, the last of which names the `;`-separated columns `s_m; x_m; y_m; psi_rad; kappa_radpm;
vx_mps; ax_mps2`; only x, y and vx are used, the rest follows from them), or built from a
centerline with a speed from its curvature (`Raceline.from_path`, for circuits without a file).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from f1exp.tracks import geometry
from f1exp.tracks.errors import TrackError

COLUMNS = ("x_m", "y_m", "vx_mps")


class Raceline:
    """Closed path `xy` (N, 2), last point != first, driven in order, speeds `speed` (N,) m/s.

    `s` (N,) is the arc length at each point and `length` the loop's; the segment from the last
    point back to the first closes the loop.
    """

    def __init__(self, xy: np.ndarray, speed: np.ndarray, source: str = "raceline") -> None:
        xy = np.asarray(xy, dtype=np.float64)
        speed = np.asarray(speed, dtype=np.float64)
        if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) < 3 or speed.shape != (len(xy),):
            raise TrackError(
                f"a raceline needs (N >= 3, 2) points and N speeds, got {xy.shape}, {speed.shape}",
                source,
            )
        if not (np.all(np.isfinite(xy)) and np.all(np.isfinite(speed)) and np.all(speed > 0)):
            raise TrackError("raceline points must be finite and speeds > 0", source)
        cum = geometry.cumulative_length(xy)
        if np.any(np.diff(cum) == 0):
            raise TrackError("the raceline repeats a point (zero-length segment)", source)
        self.xy, self.speed, self.source = xy, speed, source
        self.s, self.length = cum[:-1], float(cum[-1])

    @property
    def lap_time(self) -> float:
        """Seconds to drive one lap at the target speeds: sum of ds / v, with 1 / v taken by the
        trapezoid rule between consecutive points (the closing segment included)."""
        ds = np.diff(geometry.cumulative_length(self.xy))
        inv = 1.0 / self.speed
        return float(np.sum(ds * 0.5 * (inv + np.roll(inv, -1))))

    def scaled(self, factor: float) -> Raceline:
        """The same line on a track scaled by `factor`: lengths times factor, speeds times
        sqrt(factor), which keeps every lateral and longitudinal acceleration (v^2 / R)."""
        return Raceline(self.xy * factor, self.speed * np.sqrt(factor), self.source)

    @classmethod
    def from_path(
        cls,
        xy: np.ndarray,
        lateral_acceleration: float,
        acceleration: float,
        braking: float,
        top_speed: float,
        source: str = "centerline",
    ) -> Raceline:
        """A speed profile along a closed path: at most sqrt(a_lat / |curvature|) and top_speed,
        reached and left within the acceleration and braking limits (m/s^2).

        Curvature is that of the circle through each point and its two neighbours. A forward pass
        caps each speed by what accelerating from the previous one allows, a backward pass by
        what braking to the next one allows; two laps of each settle the wrap-around.
        """
        for name, value in (
            ("lateral_acceleration", lateral_acceleration),
            ("acceleration", acceleration),
            ("braking", braking),
            ("top_speed", top_speed),
        ):
            if not value > 0:
                raise TrackError(f"{name} must be > 0, got {value}", source)
        p = np.asarray(xy, dtype=np.float64)
        a, b, c = np.roll(p, 1, axis=0), p, np.roll(p, -1, axis=0)
        ab, bc, ca = (np.hypot(*(u - v).T) for u, v in ((a, b), (b, c), (c, a)))
        twice_area = np.abs((b - a)[:, 0] * (c - b)[:, 1] - (b - a)[:, 1] * (c - b)[:, 0])
        curvature = 2.0 * twice_area / np.maximum(ab * bc * ca, np.finfo(float).tiny)
        with np.errstate(divide="ignore"):
            v = np.minimum(top_speed, np.sqrt(lateral_acceleration / curvature))
        ds = bc  # from point i to point i + 1
        n = len(v)
        for _ in range(2):
            for i in range(n):
                nxt = (i + 1) % n
                v[nxt] = min(v[nxt], np.sqrt(v[i] ** 2 + 2.0 * acceleration * ds[i]))
        for _ in range(2):
            for i in range(n - 1, -1, -1):
                nxt = (i + 1) % n
                v[i] = min(v[i], np.sqrt(v[nxt] ** 2 + 2.0 * braking * ds[i]))
        return cls(p, v, source)


def _columns(line: str, path: str, number: int) -> list[int]:
    names = [name.strip() for name in line.lstrip("#").split(";")]
    missing = [c for c in COLUMNS if c not in names]
    if missing:
        raise TrackError(f"the header names columns {names}: {missing} missing", path, number)
    return [names.index(c) for c in COLUMNS]


def read_raceline(path: str | Path) -> Raceline:
    """The raceline of a TUMFTM raceline file; a TrackError names the file and line.

    A last row repeating the first (as in f1tenth_racetracks) is dropped: the loop is closed by
    the segment back to the first point."""
    path = str(path)
    try:
        text = Path(path).read_text()
    except (OSError, UnicodeDecodeError) as err:
        raise TrackError(f"cannot read the raceline file: {err}", path) from None
    order, rows = None, []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            if ";" in line and not rows:
                order = _columns(line, path, number)
            continue
        if order is None:
            raise TrackError(
                f"data before a '# ...' header naming the columns {list(COLUMNS)}", path, number
            )
        cells = [cell.strip() for cell in line.split(";")]
        try:
            values = [float(cells[k]) for k in order]
        except (IndexError, ValueError):
            raise TrackError(
                f"expected numbers in columns {list(COLUMNS)}: {line!r}", path, number
            ) from None
        if not np.all(np.isfinite(values)) or values[2] <= 0:
            raise TrackError(f"need finite x, y and a speed > 0, got {values}", path, number)
        rows.append(values)
    if len(rows) > 1 and rows[-1][:2] == rows[0][:2]:
        rows.pop()
    if len(rows) < 3:
        raise TrackError(f"{len(rows)} raceline points, need at least 3", path)
    data = np.array(rows)
    return Raceline(data[:, :2], data[:, 2], source=path)
