"""What the benchmarks share about a peer (sheeprl, f1tenth_gym): its own environment under the
cache folder, made once, and its driver, a subprocess that answers JSON lines."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path


def peer_python(name: str, want: dict, install: Callable[[list[str]], None]) -> Path:
    """The interpreter of ~/.cache/f1exp/peers/NAME, a uv environment made (again) when its stamp
    differs from `want` (what should be installed); `install` gets the `uv pip install` command."""
    cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    root = cache / "f1exp" / "peers" / name
    stamp, python = root / "f1exp-installed.json", root / "bin" / "python"
    if stamp.exists() and json.loads(stamp.read_text()) == want:
        return python
    print(f"creating the {name} environment in {root} ...", file=sys.stderr)
    start = time.perf_counter()
    version = f"{sys.version_info.major}.{sys.version_info.minor}"
    subprocess.run(["uv", "venv", "--clear", "-q", "--python", version, str(root)], check=True)
    install(["uv", "pip", "install", "-q", "--python", str(python)])
    stamp.write_text(json.dumps(want))
    print(f"installed in {time.perf_counter() - start:.0f} s", file=sys.stderr)
    return python


class Driver:
    """A peer's driver script in its own interpreter: the JSON line it starts with (`info`), then
    one JSON line answered per request. Its stderr is kept and shown if it exits."""

    def __init__(self, python: Path, script: Path, argv: list[str], env: dict | None = None):
        self.log = tempfile.TemporaryFile("w+")
        env = dict(os.environ, **(env or {}))
        env.pop("VIRTUAL_ENV", None)  # ours: the peer runs in its own
        self.proc = subprocess.Popen(
            [str(python), str(script), *argv],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self.log,
            text=True,
            env=env,
        )
        self.name = script.stem
        self.info = self._read()

    def _read(self) -> dict:
        line = self.proc.stdout.readline()
        if not line:
            self.proc.wait()
            self.log.seek(0)
            tail = self.log.read()[-3000:]
            raise RuntimeError(f"{self.name} exited ({self.proc.returncode}):\n{tail}")
        return json.loads(line)

    def ask(self, request: dict) -> dict:
        self.proc.stdin.write(json.dumps(request) + "\n")
        self.proc.stdin.flush()
        return self._read()

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait()
        self.log.close()
