"""The leaderboard's files: a Markdown table, the same rows as CSV, and one PNG grid of every
circuit's trajectories (coloured by speed)."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from f1exp.evaluation.leaderboard import CircuitRow, totals
from f1exp.evaluation.record import end_reasons

COLUMNS = (
    "circuit",
    "length_m",
    "raceline_s",
    "clean_runs",
    "runs",
    "clean_share",
    "clean_laps",
    "laps",
    "lap_time_s",  # the median over runs of each run's fastest lap
    "lap_time_min_s",
    "lap_time_max_s",
    "ratio",
    "collisions",
    "progress",
    "end_reasons",  # e.g. laps:2 collision:1
)


def _fmt(value, digits: int) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def _round(value, digits: int):
    return None if value is None else round(value, digits)


def csv_rows(rows: list[CircuitRow]) -> list[dict]:
    out = []
    for r in rows:
        spread = r.lap_time_range or (None, None)
        reasons = end_reasons(r.episodes)
        out.append(
            {
                "circuit": r.name,
                "length_m": round(r.length, 1),
                "raceline_s": _round(r.raceline_time, 2),
                "clean_runs": r.clean_runs,
                "runs": r.seeds,
                "clean_share": round(r.clean_share, 3),
                "clean_laps": r.clean_laps,
                "laps": r.laps_wanted,
                "lap_time_s": _round(r.lap_time, 2),
                "lap_time_min_s": _round(spread[0], 2),
                "lap_time_max_s": _round(spread[1], 2),
                "ratio": _round(r.ratio, 3),
                "collisions": r.collisions,
                "progress": round(r.progress, 3),
                "end_reasons": " ".join(f"{k}:{v}" for k, v in reasons.items()),
            }
        )
    return out


def _lap_cell(r: CircuitRow) -> str:
    """The median fastest lap, with the range over seeds when they differ."""
    if r.lap_time is None:
        return "-"
    low, high = r.lap_time_range
    return (
        f"{r.lap_time:.2f}"
        if r.seeds == 1 or low == high
        else f"{r.lap_time:.2f} ({low:.2f}-{high:.2f})"
    )


def write_csv(rows: list[CircuitRow], path: Path) -> None:
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        for row in csv_rows(rows):
            writer.writerow({k: "" if v is None else v for k, v in row.items()})


def markdown(rows: list[CircuitRow], title: str) -> str:
    t = totals(rows)
    seeds = t["seeds"] or 1
    lines = [
        f"## {title}",
        "",
        f"Each circuit over {seeds} seed{'s' if seeds > 1 else ''}: clean runs = runs with every "
        "lap asked for and no collision; lap time = median (min-max) of the runs' fastest laps.",
        "",
        "| circuit | length (m) | raceline (s) | clean runs | clean laps | lap time (s) "
        "| x raceline | collisions | progress |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r.name} | {r.length:.0f} | {_fmt(r.raceline_time, 1)} | "
            f"{r.clean_runs}/{r.seeds} | {r.clean_laps}/{r.laps_wanted} | {_lap_cell(r)} | "
            f"{_fmt(r.ratio, 3)} | {r.collisions} | {r.progress:.3f} |"
        )
    lines.append(
        f"| **total** | | | **{t['clean_runs']}/{t['runs']}** "
        f"({t['clean_circuits']}/{t['circuits']} circuits clean on every seed, "
        f"{t['clean_any']}/{t['circuits']} on at least one) | "
        f"**{t['clean_laps']}/{t['laps_wanted']}** | | "
        f"**median {_fmt(t['median_ratio'], 3)}** (of {t['ratio_circuits']}) | "
        f"{t['collisions']} | {t['mean_progress']:.3f} |"
    )
    if t["time_limited"]:
        lines += [
            "",
            f"**{t['time_limited']} episode(s) ended at the time limit** before their laps.",
        ]
    return "\n".join(lines) + "\n"


def save_grid_png(rows: list[CircuitRow], path: Path, title: str, columns: int) -> Path:
    """Every circuit's walls and the first episode's path, coloured by speed, in one picture."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.collections import LineCollection
    from matplotlib.colors import LinearSegmentedColormap, Normalize
    from matplotlib.figure import Figure

    from f1exp.sim.render import SPEED_RAMP

    cols = max(1, min(columns, len(rows)))
    grid = math.ceil(len(rows) / cols)
    fig = Figure(figsize=(3.2 * cols, 3.0 * grid + 0.6), dpi=90)
    FigureCanvasAgg(fig)
    cmap = LinearSegmentedColormap.from_list("speed", SPEED_RAMP / 255.0)
    top = max([float(np.max(r.episodes[0].speeds)) for r in rows] + [1e-6])
    norm = Normalize(0.0, top)
    for k, r in enumerate(rows):
        ax = fig.add_subplot(grid, cols, k + 1)
        for wall in (r.track.left_wall, r.track.right_wall):
            loop = np.vstack([wall, wall[:1]])
            ax.plot(loop[:, 0], loop[:, 1], color="0.3", linewidth=0.5)
        ep = r.episodes[0]
        xy = np.asarray(ep.trajectory, dtype=np.float64)
        if len(xy) > 1:
            lines = LineCollection(np.stack([xy[:-1], xy[1:]], axis=1), cmap=cmap, norm=norm)
            lines.set_array(np.asarray(ep.speeds, dtype=np.float64)[: len(xy) - 1])
            lines.set_linewidth(1.0)
            ax.add_collection(lines)
        if ep.collision:
            ax.plot(*xy[-1], "rx", markersize=8)
        lap = f"{r.lap_time:.1f} s" if r.lap_time is not None else "no lap"
        ratio = f" ({r.ratio:.2f}x)" if r.ratio is not None else ""
        ax.set_title(f"{r.name}: {lap}{ratio}", fontsize=8)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(f"{title}  (path coloured by speed, 0-{top:.1f} m/s; x: collision)")
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, bbox_inches="tight")
    return out
