"""Imports point down the floors of the data flow: a package never imports one above it."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "f1exp"
# Lowest first. The sensors (beam geometry, preprocessing) sit below the simulators that cast
# their beams; the evaluation below the training that evaluates periodically; ros (deployment
# and sim=ros) and the entry points on top.
FLOORS = [
    ["config", "cli", "run_record", "machine"],
    ["tracks"],
    ["sensors"],
    ["sim"],
    ["envs"],
    ["agents", "dreamer"],
    ["evaluation"],
    ["training"],
    ["ros"],
    ["sweep", "_plugins"],  # _plugins: the launchers Hydra loads from hydra_plugins
    ["train", "evaluate", "report", "leaderboard", "__init__"],
]
FLOOR = {name: level for level, names in enumerate(FLOORS) for name in names}


def package_of(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def imports(path: Path):
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module
        elif isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)


def test_every_package_has_a_floor():
    top = {p.stem for p in PACKAGE.iterdir() if p.suffix == ".py" or any(p.rglob("*.py"))}
    assert top == set(FLOOR), f"unplaced: {top - set(FLOOR)}, stale: {set(FLOOR) - top}"


def test_no_package_imports_one_above_it():
    upward = []
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        me = package_of(".".join(rel.parts))
        for module in imports(path):
            if module.startswith("f1exp.") and FLOOR[package_of(module)] > FLOOR[me]:
                upward.append(f"{rel} imports {module}")
    assert not upward, "\n".join(upward)
