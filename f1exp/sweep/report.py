"""The sweep report: per run and per group (the runs that differ only in their seed, or the
runs sharing the value of a config group or key), the final evaluation as the interquartile
mean with a stratified bootstrap 95 % confidence interval over seeds (rliable; the values
themselves below 3 runs), the env steps and training minutes to the first clean lap,
updates/s, env steps/s; the groups at an equal budget (f1exp/sweep/matched.py); failed and
unfinished runs listed with their reason. Written as report.md, runs.csv, curves.png and
profile.png (f1exp-report; Hydra's sweeps write it into their folder at the end)."""

from __future__ import annotations

import csv
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from f1exp.sweep.runs import Run, first_clean_lap, last
from f1exp.sweep.stats import Estimate, iqm_interval

COLUMNS = (
    "run", "status", "group", "seed", "env_steps", "objective", "final_progress",
    "final_lap_time", "collision_rate", "first_lap_step", "first_lap_minutes", "updates_per_s",
    "env_steps_per_s", "error",
)  # fmt: skip


@dataclass
class Bootstrap:
    """How a group's numbers are summarised (conf/hydra/default.yaml sweep_report, or
    f1exp-report's options)."""

    confidence: float = 0.95
    resamples: int = 10000
    seed: int = 0
    min_runs: int = 3  # fewer runs: their values, no interval

    def __call__(self, values) -> Estimate | None:
        return iqm_interval(values, self.confidence, self.resamples, self.seed, self.min_runs)

    def text(self, values, fmt: str) -> str:
        """ "IQM [low, high]", or the values themselves where the runs are too few."""
        est = self(values)
        if est is None:
            return "-"
        if est.low is None:
            shown = ", ".join(fmt.format(v) for v in est.values)
            return f"{shown} (n < {self.min_runs}: no interval)"
        return f"{fmt.format(est.iqm)} [{fmt.format(est.low)}, {fmt.format(est.high)}]"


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
        "env_steps_per_s": _steps_per_second(details),
        "error": run.error,
    }


def _steps_per_second(details: dict) -> float | None:
    """Env steps per second of training wall-clock, evaluations included (run.json)."""
    if not details.get("minutes") or details.get("step") is None:
        return None
    return float(details["step"]) / (60.0 * float(details["minutes"]))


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


def group_table(rows: list[dict], ci: Bootstrap) -> str:
    by_group = defaultdict(list)
    for row in rows:
        by_group[row["group"]].append(row)
    pct = f"{ci.confidence:.0%}"
    lines = [
        f"| group | runs done | final eval progress, IQM [{pct} CI] | final eval lap time, s "
        f"| env steps to first clean lap | training minutes to first clean lap | updates/s "
        f"| env steps/s | objective |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, group in sorted(by_group.items()):
        done = [r for r in group if r["status"] in ("completed", "unknown")]
        lapped = [r for r in done if r["first_lap_step"] is not None]
        timed = [r["final_lap_time"] for r in done if r["final_lap_time"] is not None]
        cells = [
            name,
            f"{len(done)} of {len(group)}",
            ci.text([r["final_progress"] for r in done], "{:.2f}"),
            f"{ci.text(timed, '{:.1f}')} ({len(timed)} lapped)" if timed else "no lap",
            f"{ci.text([r['first_lap_step'] for r in lapped], '{:,.0f}')} "
            f"({len(lapped)} of {len(done)})",
            ci.text([r["first_lap_minutes"] for r in lapped], "{:.1f}"),
            ci.text([r["updates_per_s"] for r in done], "{:.2f}"),
            ci.text([r["env_steps_per_s"] for r in done], "{:.1f}"),
            ci.text([r["objective"] for r in done], "{:.3f}"),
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
    from f1exp.sweep.matched import matched_tables, points
    from f1exp.sweep.profile import plot_profiles

    out.mkdir(parents=True, exist_ok=True)
    rows = rows_of(runs, key)
    curves = defaultdict(list)  # the completed runs' evaluations, by group
    for run, row in zip(runs, rows, strict=True):
        if row["status"] in ("completed", "unknown"):
            curves[row["group"]].append(points(run.scalars()))
    grouped_by = key or "the overrides that vary (runs differing only in seed together)"
    text = [
        f"# Sweep report: {len(rows)} run(s), grouped by {grouped_by}",
        "",
        "Interquartile means (the mean of the middle 50 % of the group's runs) with a "
        f"{ci.confidence:.0%} stratified percentile bootstrap interval ({ci.resamples} "
        f"resamples, rliable); under {ci.min_runs} runs the runs' own values and no interval. "
        "First clean lap: the first evaluation with a lap and no collision; minutes are "
        "training wall-clock over every session of the run. curves.png: each run thin, the "
        "group's median thick, the band its runs' min-max; profile.png: the fraction of a "
        "group's runs whose final evaluation progress exceeds each value.",
        "",
        group_table(rows, ci),
        "",
        "## At an equal budget",
        "",
        "Each completed run's evaluation at the largest env step, and at the largest training "
        "minute, that every completed run's evaluations reached (its last evaluation at or "
        "before it); clean: a lap and no collision.",
        "",
        matched_tables(curves, ci),
        "",
        "## Failed and unfinished runs",
        "",
        problems(rows),
        "",
    ]
    paths = {
        "markdown": out / "report.md",
        "csv": out / "runs.csv",
        "png": out / "curves.png",
        "profile": out / "profile.png",
    }
    paths["markdown"].write_text("\n".join(text))
    with paths["csv"].open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    groups = {r.path: row["group"] for r, row in zip(runs, rows, strict=True)}
    if not plot_groups(runs, groups, paths["png"]):
        del paths["png"]  # no run has curves (evaluation runs)
    if not plot_profiles(rows, paths["profile"]):
        del paths["profile"]  # no run finished with an evaluation
    return paths
