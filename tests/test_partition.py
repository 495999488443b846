"""The README's test commands split the suite: `uv run pytest` (the fast set),
`uv run pytest -m integration` and `uv run pytest -m slow` together run every test once."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

# One process collects every selection: the test modules are imported once (pytest's importlib
# mode reuses them), not once per selection. None: the plain command, pyproject's addopts.
COLLECT = """
import json, sys
import pytest

class Items:
    def pytest_collection_finish(self, session):
        self.ids = [item.nodeid for item in session.items]

found = {}
for expr in (None, "integration", "slow", ""):
    items = Items()
    args = ["--collect-only", "-q", "-p", "no:cacheprovider", "--assert=plain", "-n", "0"]
    code = pytest.main(args + ([] if expr is None else ["-m", expr]), plugins=[items])
    assert code in (0, 5), f"collecting -m {expr!r} exited {code}"  # 5: nothing selected
    found[str(expr)] = items.ids
print("IDS=" + json.dumps(found))
"""


@pytest.mark.integration  # four collections of the whole suite: a check for CI, not the loop
def test_fast_integration_and_slow_sets_run_every_test_exactly_once():
    done = subprocess.run([sys.executable, "-c", COLLECT], cwd=REPO, capture_output=True,
                          text=True, timeout=600)  # fmt: skip
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    line = next(x for x in done.stdout.splitlines() if x.startswith("IDS="))
    found = json.loads(line.removeprefix("IDS="))
    everything = found[""]
    assert len(everything) > 100 and len(set(everything)) == len(everything)
    sets = {"fast": found["None"], "integration": found["integration"], "slow": found["slow"]}
    sets = {name: set(ids) for name, ids in sets.items()}
    assert all(sets.values()), {name: len(ids) for name, ids in sets.items()}
    for a, b in (("fast", "integration"), ("fast", "slow"), ("integration", "slow")):
        assert not sets[a] & sets[b], f"in {a} and {b}: {sorted(sets[a] & sets[b])}"
    union = set().union(*sets.values())
    assert union == set(everything), f"in no set: {sorted(set(everything) - union)}"
