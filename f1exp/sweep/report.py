"""The sweep report: per run and per group (the runs that differ only in their seed, or the
runs sharing the value of a config group or key), the final evaluation with a bootstrap 95 %
confidence interval over seeds, the env steps and training minutes to the first clean lap,
updates/s; failed and unfinished runs listed with their reason. Written as report.md,
runs.csv and curves.png (f1exp-report; Hydra's sweeps write it into their folder at the end)."""

from __future__ import annotations

import csv
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from f1exp.sweep.runs import Run, first_clean_lap, last
from f1exp.sweep.stats import bootstrap_ci

COLUMNS = (
    "run", "status", "group", "seed", "env_steps", "objective", "final_progress",
    "final_lap_time", "collision_rate", "first_lap_step", "first_lap_minutes", "updates_per_s",
    "error",
)  # fmt: skip


@dataclass
class Bootstrap:
    confidence: float = 0.95
    resamples: int = 10000
    seed: int = 0

    def __call__(self, values) -> tuple[float, float, float] | None:
        return bootstrap_ci(values, self.confidence, self.resamples, self.seed)


def run_row(run: Run, group: str) -> dict:
    """What one run achieved: from its record where it finished, its curves otherwise."""
    scalars = run.scalars()
    details = run.record.get("details") or {}
    first_minutes = scalars.get("eval/first_lap_minutes")
    updates = scalars.get("perf/updates_per_s")
    active = updates[1][updates[1] > 0] if updates is not None else np.array([])
    steps = scalars["eval/progress"][0][-1] if "eval/progress" in scalars else details.get("step")
    overrides = run.record.get("overrides") or []
    seed = next((o.split("=", 1)[1] for o in overrides if o.startswith("seed=")), None)
    return {
        "run": run.path.name,
        "status": run.status,
        "group": group,
        "seed": seed,
        "env_steps": None if steps is None else int(steps),
        "objective": run.record.get("objective"),
        "final_progress": details.get("mean_progress", last(scalars, "eval/progress")),
        "final_lap_time": details.get("mean_lap_time", last(scalars, "eval/lap_time")),
        "collision_rate": details.get("collision_rate", last(scalars, "eval/collision_rate")),
        "first_lap_step": first_clean_lap(scalars),
        "first_lap_minutes": float(first_minutes[1][0]) if first_minutes is not None else None,
        "updates_per_s": float(active.mean()) if active.size else None,
        "error": run.error,
    }


def sweep_groups(runs: list[Run]) -> dict[Path, str]:
    """The runs that differ only in their seed form a group: named by the overrides that vary
    between the runs, less the seed."""
    overrides = {r.path: [o for o in r.record.get("overrides") or [] if "=" in o] for r in runs}
    common = set.intersection(*(set(o) for o in overrides.values())) if overrides else set()
    out = {}
    for path, own in overrides.items():
        varying = [o for o in own if o not in common and not o.startswith(("seed=", "resume="))]
        out[path] = " ".join(varying) or "all"
    return out


def rows_of(runs: list[Run], key: str | None) -> list[dict]:
    names = sweep_groups(runs) if key is None else {r.path: r.group(key) for r in runs}
    return [run_row(r, names[r.path]) for r in runs]


def _fmt(stat, fmt: str) -> str:
    if stat is None:
        return "-"
    mean, low, high = stat
    return (
        fmt.format(mean)
        if low == high
        else f"{fmt.format(mean)} [{fmt.format(low)}, {fmt.format(high)}]"
    )


def group_table(rows: list[dict], ci: Bootstrap) -> str:
    by_group = defaultdict(list)
    for row in rows:
        by_group[row["group"]].append(row)
    pct = f"{ci.confidence:.0%}"
    lines = [
        f"| group | runs done | final eval progress [{pct} CI] | final eval lap time, s "
        f"| env steps to first clean lap | training minutes to first clean lap | updates/s "
        f"| objective |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, group in sorted(by_group.items()):
        done = [r for r in group if r["status"] in ("completed", "unknown")]
        lapped = [r for r in done if r["first_lap_step"] is not None]
        timed = [r["final_lap_time"] for r in done if r["final_lap_time"] is not None]
        cells = [
            name,
            f"{len(done)} of {len(group)}",
            _fmt(ci([r["final_progress"] for r in done]), "{:.2f}"),
            f"{_fmt(ci(timed), '{:.1f}')} ({len(timed)} lapped)" if timed else "no lap",
            f"{_fmt(ci([r['first_lap_step'] for r in lapped]), '{:,.0f}')} "
            f"({len(lapped)} of {len(done)})",
            _fmt(ci([r["first_lap_minutes"] for r in lapped]), "{:.1f}"),
            _fmt(ci([r["updates_per_s"] for r in done]), "{:.2f}"),
            _fmt(ci([r["objective"] for r in done]), "{:.3f}"),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def problems(rows: list[dict]) -> str:
    bad = [r for r in rows if r["status"] not in ("completed", "unknown")]
    if not bad:
        return "Every run completed."
    lines = ["| run | status | reached env step | reason |", "|---|---|---|---|"]
    for r in bad:
        reason = r["error"] or (
            "no end recorded: killed, or still going" if r["status"] == "running" else "-"
        )
        lines.append(f"| {r['run']} | {r['status']} | {r['env_steps']} | {reason} |")
    return "\n".join(lines)


def write_report(runs: list[Run], key: str | None, out: Path, ci: Bootstrap) -> dict:
    """report.md, runs.csv and curves.png in `out`; returns their paths."""
    from f1exp.sweep.curves import plot_groups

    out.mkdir(parents=True, exist_ok=True)
    rows = rows_of(runs, key)
    grouped_by = key or "the overrides that vary (runs differing only in seed together)"
    text = [
        f"# Sweep report: {len(rows)} run(s), grouped by {grouped_by}",
        "",
        f"Means with a {ci.confidence:.0%} percentile bootstrap interval over the group's runs "
        f"({ci.resamples} resamples); one run gives no interval. First clean lap: the first "
        "evaluation with a lap and no collision; minutes are training wall-clock over every "
        "session of the run.",
        "",
        group_table(rows, ci),
        "",
        "## Failed and unfinished runs",
        "",
        problems(rows),
        "",
    ]
    paths = {"markdown": out / "report.md", "csv": out / "runs.csv", "png": out / "curves.png"}
    paths["markdown"].write_text("\n".join(text))
    with paths["csv"].open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    groups = {r.path: row["group"] for r, row in zip(runs, rows, strict=True)}
    if not plot_groups(runs, groups, paths["png"], ci):
        del paths["png"]  # no run has curves (evaluation runs)
    return paths
