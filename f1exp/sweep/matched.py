"""A sweep's groups compared at an equal budget, read from their evaluation curves: at the
largest env step that every run's evaluations reached, and at the largest training minute
(eval/minutes, the trainer's clock at each evaluation) that every run reached. Learners that
differ in their cost per env step (DreamerV3 updates a world model; SAC and PPO do not) rank
differently under the two, which is why both are shown."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Point:
    """One evaluation of one run."""

    step: int
    minutes: float | None
    progress: float
    collision_rate: float
    lap_time: float | None

    @property
    def clean(self) -> bool:  # a lap and no collision
        return self.progress >= 1.0 and self.collision_rate == 0.0


def points(scalars: dict) -> list[Point]:
    """A run's evaluations in step order, from its TensorBoard scalars."""
    if "eval/progress" not in scalars or "eval/collision_rate" not in scalars:
        return []
    steps, progress, _ = scalars["eval/progress"]
    collisions, laps, minutes = (_by_step(scalars, tag) for tag in _TAGS)
    # a resumed run may log a step twice: its last record of each step counts
    latest = {int(s): float(v) for s, v in zip(steps, progress, strict=True)}
    return [
        Point(s, minutes.get(s), v, float(collisions.get(s, np.nan)), laps.get(s))
        for s, v in sorted(latest.items())
    ]


_TAGS = ("eval/collision_rate", "eval/lap_time", "eval/minutes")


def _by_step(scalars: dict, tag: str) -> dict:
    return dict(zip(*scalars[tag][:2], strict=True)) if tag in scalars else {}


def at_step(run: list[Point], step: int) -> Point | None:
    """The run's last evaluation at or before `step`."""
    before = [p for p in run if p.step <= step]
    return before[-1] if before else None


def at_minutes(run: list[Point], minutes: float) -> Point | None:
    """The run's last evaluation at or before `minutes` of training."""
    before = [p for p in run if p.minutes is not None and p.minutes <= minutes + 1e-9]
    return before[-1] if before else None


def common_budget(runs: list[list[Point]]) -> tuple[int | None, float | None]:
    """The largest env step, and training minute, that every run's evaluations reached (None:
    some run has no evaluation, or no minutes logged). The step is the largest one every run
    evaluated at (the periodic evaluations' grid, not a final evaluation at a run's own odd
    last step); without one in common, the smallest of the runs' last steps."""
    if not runs or any(not r for r in runs):
        return None, None
    shared = set.intersection(*({p.step for p in r} for r in runs))
    step = max(shared) if shared else min(r[-1].step for r in runs)
    timed = [[p.minutes for p in r if p.minutes is not None] for r in runs]
    minutes = None if any(not t for t in timed) else min(max(t) for t in timed)
    return step, minutes


def matched_tables(curves: dict[str, list[list[Point]]], ci) -> str:
    """Markdown: one table at equal env steps, one at equal training minutes. `curves` maps a
    group to its runs' evaluations; `ci` is the report's Bootstrap (IQM and interval)."""
    step, minutes = common_budget([run for runs in curves.values() for run in runs])
    if step is None:
        return "No run has evaluations to compare."
    out = [_table(curves, f"At equal env steps: {step:,}", lambda r: at_step(r, step), ci)]
    if minutes is None:
        out.append("No equal-minutes comparison: some run logged no eval/minutes.")
    else:
        title = f"At equal training minutes: {minutes:.1f}"
        out.append(_table(curves, title, lambda r: at_minutes(r, minutes), ci))
    return "\n\n".join(out)


def _table(curves, title: str, pick, ci) -> str:
    pct = f"{ci.confidence:.0%}"
    lines = [
        f"### {title}",
        "",
        f"| group | env steps | eval progress, IQM [{pct} CI] | eval lap time, s | clean runs |",
        "|---|---|---|---|---|",
    ]
    for group, runs in sorted(curves.items()):
        found = [p for p in map(pick, runs) if p is not None]
        if not found:
            lines.append(f"| {group} | - | no evaluation by then | - | - |")
            continue
        timed = [p.lap_time for p in found if p.lap_time is not None]
        lines.append(
            f"| {group} | {ci.text([p.step for p in found], '{:,.0f}')} "
            f"| {ci.text([p.progress for p in found], '{:.2f}')} "
            f"| {ci.text(timed, '{:.1f}') if timed else 'no lap'} "
            f"| {sum(p.clean for p in found)} of {len(found)} |"
        )
    return "\n".join(lines)
