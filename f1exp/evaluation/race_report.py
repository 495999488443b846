"""f1exp-race's tables: one row per car of every race (Markdown and CSV), and the totals per
driver (races finished, wins, mean position, the share of races finished ahead of each other
driver, overtakes and contacts per race)."""

from __future__ import annotations

import csv
from pathlib import Path

from f1exp.evaluation.races import RaceResult

# One row per car and race, in finishing order within a race.
COLUMNS = (
    "circuit",
    "seed",
    "position",
    "driver",
    "grid",
    "result",
    "laps",
    "race_time",
    "out_time",
    "gap",
    "overtakes",
    "overtaken",
    "wall_contacts",
    "car_contacts",
    "car_contacts_at_fault",
)


def race_rows(races: list[RaceResult]) -> list[dict]:
    rows = []
    for race in races:
        for car in race.by_position():
            row = {"circuit": race.circuit, "seed": race.seed}
            row.update({k: getattr(car, k) for k in COLUMNS if k not in row})
            rows.append(row)
    return rows


def totals(races: list[RaceResult], drivers: list[str]) -> dict:
    """Per driver: races, finished, wins, mean position, overtakes; `ahead[a][b]`, the share of
    races a was classified ahead of b; and per race the car-car contacts (each once, not once
    per car), the wall contacts and the overtakes."""
    per = {}
    for d in drivers:
        cars = [c for r in races for c in r.cars if c.driver == d]
        per[d] = {
            "races": len(cars),
            "finished": sum(c.finished for c in cars),
            "wins": sum(c.position == 1 for c in cars),
            "mean_position": sum(c.position for c in cars) / len(cars) if cars else None,
            "overtakes": sum(c.overtakes for c in cars),
            "car_contacts_at_fault": sum(c.car_contacts_at_fault for c in cars),
        }
    ahead = {a: {} for a in drivers}
    for a in drivers:
        for b in drivers:
            if a == b:
                continue
            both = [r for r in races if {a, b} <= {c.driver for c in r.cars}]
            wins = sum(_car(r, a).position < _car(r, b).position for r in both)
            ahead[a][b] = wins / len(both) if both else None
    n = max(len(races), 1)
    return {
        "races": len(races),
        "drivers": per,
        "ahead": ahead,
        "car_contacts_per_race": sum(r.car_contacts for r in races) / n,
        "wall_contacts_per_race": sum(c.wall_contacts for r in races for c in r.cars) / n,
        "overtakes_per_race": sum(len(r.overtakes) for r in races) / n,
    }


def _car(race: RaceResult, driver: str):
    return next(c for c in race.cars if c.driver == driver)


def _cell(value) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.2f}"
    return str(value)


def markdown(races: list[RaceResult], drivers: list[str], title: str) -> str:
    lines = [f"# {title}", "", "| " + " | ".join(COLUMNS) + " |"]
    lines.append("|" + "---|" * len(COLUMNS))
    for row in race_rows(races):
        lines.append("| " + " | ".join(_cell(row[k]) for k in COLUMNS) + " |")
    t = totals(races, drivers)
    lines += ["", f"## Totals over {t['races']} races", ""]
    head = ["driver", "races", "finished", "wins", "mean position", "overtakes",
            "car contacts at fault", *[f"ahead of {b}" for b in drivers]]  # fmt: skip
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for d in drivers:
        p = t["drivers"][d]
        shares = [t["ahead"][d].get(b) if b != d else None for b in drivers]
        cells = [d, p["races"], p["finished"], p["wins"], p["mean_position"], p["overtakes"],
                 p["car_contacts_at_fault"], *[_share(s) for s in shares]]  # fmt: skip
        lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    lines += [
        "",
        f"Per race: {t['car_contacts_per_race']:.2f} car contacts, "
        f"{t['wall_contacts_per_race']:.2f} wall contacts, "
        f"{t['overtakes_per_race']:.2f} overtakes.",
        "",
    ]
    return "\n".join(lines)


def _share(value) -> str | None:
    return None if value is None else f"{100 * value:.0f} %"


def write_csv(races: list[RaceResult], path: Path) -> None:
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(race_rows(races))
