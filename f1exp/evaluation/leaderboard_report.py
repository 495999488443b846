"""The leaderboard's files: a Markdown table, the same rows as CSV, and one PNG grid of every
circuit's trajectories (coloured by speed)."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from f1exp.evaluation.leaderboard import CircuitRow, totals

COLUMNS = (
    "circuit",
    "length_m",
    "raceline_s",
    "clean_laps",
    "laps",
    "lap_time_s",
    "ratio",
    "collisions",
    "progress",
)


def _fmt(value, digits: int) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def csv_rows(rows: list[CircuitRow]) -> list[dict]:
    return [
        {
            "circuit": r.name,
            "length_m": round(r.length, 1),
            "raceline_s": None if r.raceline_time is None else round(r.raceline_time, 2),
            "clean_laps": r.clean_laps,
            "laps": r.laps_wanted,
            "lap_time_s": None if r.lap_time is None else round(r.lap_time, 2),
            "ratio": None if r.ratio is None else round(r.ratio, 3),
            "collisions": r.collisions,
            "progress": round(r.progress, 3),
        }
        for r in rows
    ]


def write_csv(rows: list[CircuitRow], path: Path) -> None:
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        for row in csv_rows(rows):
            writer.writerow({k: "" if v is None else v for k, v in row.items()})


def markdown(rows: list[CircuitRow], title: str) -> str:
    t = totals(rows)
    lines = [
        f"## {title}",
        "",
        "| circuit | length (m) | raceline (s) | clean laps | lap time (s) | x raceline "
        "| collisions | progress |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r.name} | {r.length:.0f} | {_fmt(r.raceline_time, 1)} | "
            f"{r.clean_laps}/{r.laps_wanted} | {_fmt(r.lap_time, 2)} | {_fmt(r.ratio, 3)} | "
            f"{r.collisions} | {r.progress:.3f} |"
        )
    lines.append(
        f"| **total** | | | **{t['clean_laps']}/{t['laps_wanted']}** "
        f"({t['clean_circuits']}/{t['circuits']} circuits clean) | | "
        f"**median {_fmt(t['median_ratio'], 3)}** (of {t['ratio_circuits']}) | "
        f"{t['collisions']} | {t['mean_progress']:.3f} |"
    )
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
