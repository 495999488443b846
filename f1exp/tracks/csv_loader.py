"""Tracks from centerline CSV files (f1tenth_racetracks / TUMFTM racetrack-database format).

Format: one row per centerline point, `x_m, y_m, w_tr_right_m, w_tr_left_m` (metres, comma
separated, `#` starts a comment line), the loop closed implicitly (the last row does not repeat
the first). A `#` header naming these four columns may list them in any order.

The raw points are resampled to even spacing, smoothed with a periodic Gaussian (real
centerlines are hand-drawn or surveyed and carry kinks far tighter than the road), resampled
again and handed to `Track`, whose walls are trimmed where a corner is tighter than the
half-width. Every failure is a TrackError naming the file and, where it applies, the line.

A raceline file beside the centerline (`<Name>_raceline.csv` next to `<Name>_centerline.csv`,
see tracks/raceline.py) becomes `track.raceline` when `raceline` is true.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from f1exp.tracks import geometry
from f1exp.tracks.errors import TrackError
from f1exp.tracks.raceline import Raceline, read_raceline
from f1exp.tracks.track import Track

COLUMNS = ("x_m", "y_m", "w_tr_right_m", "w_tr_left_m")


def _header_order(names: list[str], path: str, line: int) -> list[int]:
    """Positions of COLUMNS in a header line, or TrackError naming what is wrong."""
    if sorted(names) != sorted(COLUMNS):
        raise TrackError(
            f"header lists columns {names}, expected {list(COLUMNS)} (in any order)", path, line
        )
    return [names.index(c) for c in COLUMNS]


def read_centerline(path: str) -> tuple[np.ndarray, np.ndarray]:
    """Rows of the file as (K, 4) float [x, y, w_right, w_left] and their 1-based line numbers.

    A row equal to the one before it, and a last row repeating the first, are dropped: they
    carry no geometry and would form zero-length segments.
    """
    try:
        text = Path(path).read_text()
    except (OSError, UnicodeDecodeError) as err:
        raise TrackError(f"cannot read the track file: {err}", path) from None
    order = list(range(len(COLUMNS)))
    rows, lines = [], []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            names = [name.strip() for name in line[1:].split(",")]
            if not rows and len(names) > 1:
                order = _header_order(names, path, number)
            continue
        cells = [cell.strip() for cell in line.split(",")]
        if len(cells) != len(COLUMNS):
            raise TrackError(
                f"expected {len(COLUMNS)} comma-separated values ({', '.join(COLUMNS)}), "
                f"got {len(cells)}",
                path,
                number,
            )
        values = []
        for name, position in zip(COLUMNS, order, strict=True):
            try:
                value = float(cells[position])
            except ValueError:
                value = None
            if value is None or not np.isfinite(value):
                raise TrackError(
                    f"column {position + 1} ({name}) is not a finite number: {cells[position]!r}",
                    path,
                    number,
                )
            values.append(value)
        for name, value in zip(COLUMNS[2:], values[2:], strict=True):
            if value <= 0:
                raise TrackError(f"{name} must be > 0, got {value}", path, number)
        if rows and values[:2] == rows[-1][:2]:
            continue
        rows.append(values)
        lines.append(number)
    if len(rows) > 1 and rows[-1][:2] == rows[0][:2]:
        rows.pop()
        lines.pop()
    return np.array(rows, dtype=np.float64).reshape(-1, len(COLUMNS)), np.array(lines)


def raceline_path(centerline_path: str | Path) -> Path:
    """Where the raceline of a centerline file lies: `X_raceline.csv` beside `X_centerline.csv`
    (a file not named `*_centerline.csv` gets `<stem>_raceline.csv`)."""
    p = Path(centerline_path)
    return p.with_name(p.stem.removesuffix("_centerline") + "_raceline.csv")


def load_csv(
    path: str,
    scale: float = 1.0,
    *,
    spacing: float,
    smoothing: float,
    min_points: int,
    max_vertices: int,
    width_tolerance: float,
    gap_share: float,
    min_half_width: float,
    project_window: float,
    raceline: bool = True,
) -> Track:
    """A Track from a centerline CSV file (defaults in conf/track/csv.yaml).

    scale: multiplies coordinates and widths (0.1 turns a full-size TUMFTM circuit into
        F1TENTH scale).
    spacing: distance between the resampled centerline vertices, m.
    smoothing: standard deviation of the periodic Gaussian smoothing along the track, m
        (0 keeps the resampled raw shape).
    min_points: fewest data rows accepted.
    max_vertices: most resampled vertices accepted (length / spacing).
    width_tolerance, gap_share, min_half_width, project_window: see Track.
    raceline: load the raceline file beside it when there is one (scaled as the track).
    """
    # Under Hydra the working directory may be the run's output folder: a relative path means
    # the directory the program was started in (outside Hydra, the current one).
    from hydra.utils import to_absolute_path  # lazily: importing Hydra costs ~0.1 s

    path = to_absolute_path(str(path))
    if not scale > 0:
        raise TrackError(f"track.scale must be > 0, got {scale}", path)
    if not spacing > 0:
        raise TrackError(f"track.spacing must be > 0, got {spacing}", path)
    if smoothing < 0:
        raise TrackError(f"track.smoothing must be >= 0, got {smoothing}", path)
    rows, lines = read_centerline(path)
    if len(rows) < min_points:
        raise TrackError(f"{len(rows)} centerline points, need at least {min_points}", path)
    raw = rows[:, :2] * scale
    length = float(geometry.cumulative_length(raw)[-1])
    if not length / spacing <= max_vertices:
        raise TrackError(
            f"the centerline is {length:.4g} m long: {length / spacing:.3g} vertices at "
            f"track.spacing={spacing} m exceed track.max_vertices={max_vertices} "
            "(a full-size circuit needs track.scale=0.1)",
            path,
        )
    crossings = geometry.self_intersections(raw)
    if len(crossings):
        i, j = (int(v) for v in crossings[0])
        n = len(raw)
        raise TrackError(
            f"the centerline crosses itself: the segment from line {lines[i]} to line "
            f"{lines[(i + 1) % n]} meets the segment from line {lines[j]} to line "
            f"{lines[(j + 1) % n]}",
            path,
            int(lines[i]),
        )

    even, at_raw = geometry.resample_closed(raw, spacing)
    step = geometry.cumulative_length(even)[-1] / len(even)
    centerline, at_even = geometry.resample_closed(
        geometry.smooth_closed(even, smoothing / step), spacing
    )
    # Fractional raw row of each final vertex, unwrapped across the end of the loop.
    unwrapped = np.append(at_raw, len(raw))
    row = np.mod(np.interp(at_even, np.arange(len(even) + 1.0), unwrapped), len(raw))
    w_right = geometry.interp_closed(rows[:, 2] * scale, row)
    w_left = geometry.interp_closed(rows[:, 3] * scale, row)
    name = Path(path).stem.removesuffix("_centerline")
    line_file = raceline_path(path)
    racing: Raceline | None = None
    if raceline and line_file.is_file():
        racing = read_raceline(line_file)
        racing = racing if scale == 1.0 else racing.scaled(scale)
    try:
        return Track(
            name,
            centerline,
            w_left,
            w_right,
            width_tolerance,
            gap_share,
            min_half_width,
            project_window,
            raceline=racing,
        )
    except TrackError as err:
        line = None if err.index is None else int(lines[int(round(row[err.index])) % len(raw)])
        raise TrackError(err.reason, path, line) from None
