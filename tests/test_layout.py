"""Imports point down the floors of the data flow: a package never imports one above it, by an
absolute import or a relative one; the training loop and the evaluation name no learner, not
even in a `_target_` string that Hydra would import for them. (f1exp/checkpoint.py names
DreamerV3's classes as data: how configs saved before they were named by `_target_` read.)"""

import ast
import re
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "f1exp"
# Lowest first. The sensors (beam geometry, preprocessing) sit below the simulators that cast
# their beams; the learners (DreamerV3 and the stable-baselines3 ones) above the agents whose
# Policy they evaluate with; the evaluation below the training that evaluates periodically;
# ros (deployment and sim=ros) and the entry points on top. `checkpoint` is the file format
# every learner writes.
FLOORS = [
    ["config", "cli", "run_record", "machine", "checkpoint"],
    ["tracks"],
    ["sensors"],
    ["sim"],
    ["envs"],
    ["agents"],
    ["learners", "dreamer"],
    ["evaluation"],
    ["training"],
    ["ros"],
    ["sweep", "_plugins"],  # _plugins: the launchers Hydra loads from hydra_plugins
    ["train", "evaluate", "report", "leaderboard", "race", "__init__"],
]
FLOOR = {name: level for level, names in enumerate(FLOORS) for name in names}
DOTTED = re.compile(r"f1exp(\.[A-Za-z_]\w*)+")  # a module or a `_target_` below it
# What the loop is over: neither may name one learner's internals (it goes through the learner
# protocol, f1exp/learners/protocol.py, and the agent's config nodes).
LEARNER_FREE = ("training", "evaluation")
LEARNERS = ("dreamer",)


def package_of(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def absolute(module: str | None, level: int, path: Path) -> str:
    """The module an import names, with a relative one (`from ..dreamer import x`,
    `from .x import y`) resolved against the file's own package."""
    if level == 0:
        return module or ""
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    package = list(rel.parts if path.name == "__init__.py" else rel.parts[:-1])
    if path.name == "__init__.py":
        package = package[:-1]
    base = package[: len(package) - (level - 1)] if level > 1 else package
    return ".".join([*base, *([module] if module else [])])


def imports(path: Path, targets: bool = False):
    """Every module `path` imports; with `targets`, also every dotted f1exp name a string of it
    holds (a `_target_` Hydra would import)."""
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            yield absolute(node.module, node.level, path)
        elif isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif targets and isinstance(node, ast.Constant) and isinstance(node.value, str):
            if DOTTED.fullmatch(node.value):
                yield node.value


def test_relative_imports_resolve_to_their_package():
    path = PACKAGE / "training" / "trainer.py"
    assert absolute("dreamer", 2, path) == "f1exp.dreamer"
    assert absolute("collector", 1, path) == "f1exp.training.collector"
    assert absolute("agent", 1, PACKAGE / "dreamer" / "__init__.py") == "f1exp.dreamer.agent"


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


def test_the_loop_and_the_evaluation_name_no_learner():
    named = []
    for package in LEARNER_FREE:
        for path in (PACKAGE / package).rglob("*.py"):
            for module in imports(path, targets=True):
                if module.startswith("f1exp.") and package_of(module) in LEARNERS:
                    named.append(f"{path.relative_to(PACKAGE.parent)} names {module}")
    assert not named, "\n".join(named)
