"""One table over several f1exp-race runs of two cars: for the car that started from the back
of each race, against the other, the share of races it finished ahead, its finishes, overtakes
and the contacts (races with any car-car contact, its own at fault, its wall contacts).

    uv run python experiments/race_summary.py RUN_DIR [RUN_DIR ...] [--out summary.md]

RUN_DIR is an f1exp-race output folder (race.out: its results.json). "Ahead" is the finishing
order of f1exp-race (position 1 of 2). Races with more than two cars are refused.
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

HEAD = (
    "from the back",
    "against",
    "races",
    "finished ahead",
    "finished",
    "overtakes / race",
    "races with car contact",
    "its contacts at fault / race",
    "its wall contacts / race",
)


def rows(results: list[dict]) -> list[list[str]]:
    """A row per (driver from the back, driver on pole) pairing over every race given."""
    pairs: dict[tuple[str, str], list[tuple[dict, dict, dict]]] = defaultdict(list)
    for result in results:
        for race in result["races"]:
            if len(race["cars"]) != 2:
                raise SystemExit(f"{race['circuit']} seed {race['seed']}: not a two-car race")
            back, pole = sorted(race["cars"], key=lambda car: -car["grid"])
            pairs[(back["driver"], pole["driver"])].append((race, back, pole))
    table = []
    for (back_name, pole_name), races in pairs.items():
        n = len(races)
        ahead = sum(back["position"] == 1 for _, back, _ in races)
        finished = sum(back["result"] == "finished" for _, back, _ in races)
        contact = sum(race["car_contacts"] > 0 for race, _, _ in races)
        table.append(
            [
                back_name,
                pole_name,
                str(n),
                f"{ahead}/{n} ({100 * ahead / n:.0f} %)",
                f"{finished}/{n}",
                f"{sum(back['overtakes'] for _, back, _ in races) / n:.2f}",
                f"{contact}/{n} ({100 * contact / n:.0f} %)",
                f"{sum(back['car_contacts_at_fault'] for _, back, _ in races) / n:.2f}",
                f"{sum(back['wall_contacts'] for _, back, _ in races) / n:.2f}",
            ]
        )
    return table


def markdown(results: list[dict], folders: list[Path]) -> str:
    circuits = sorted({race["circuit"] for r in results for race in r["races"]})
    lines = [
        "| " + " | ".join(HEAD) + " |",
        "|" + "---|" * len(HEAD),
        *("| " + " | ".join(row) + " |" for row in rows(results)),
        "",
        f"Circuits: {', '.join(circuits)}. Runs: {', '.join(str(f) for f in folders)}.",
    ]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", type=Path, help="f1exp-race output folders")
    parser.add_argument("--out", type=Path, help="also write the table here")
    args = parser.parse_args()
    results = []
    for folder in args.runs:
        path = folder / "results.json"
        if not path.is_file():
            raise SystemExit(f"{folder}: no results.json (an f1exp-race output folder?)")
        results.append(json.loads(path.read_text()))
    text = markdown(results, args.runs)
    print(text, end="")
    if args.out:
        args.out.write_text(text)


if __name__ == "__main__":
    main()
