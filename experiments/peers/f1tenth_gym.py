"""f1tenth_gym, the peer of experiments/bench_sim.py: installed from its git source into its own
environment (experiments/peers/client.py), driven through experiments/peers/f1tenth_gym_driver.py.

f1tenth_gym is not on PyPI, and its setup.py pins gym==0.19.0 and numpy<=1.22, which do not
install on Python 3.11 (gym 0.19's setup.py does not build with current setuptools, numpy 1.22
has no 3.11 wheels). So its Python files and setup.py at the source's ref go in with --no-deps,
then gym 0.26.2 (the last gym; it passes F110Env's 4-value step through when the env checker is
off) and this environment's own numpy, numba, llvmlite, scipy, pillow and pyyaml, so both sides
compile with the same numba and LLVM.
"""

from __future__ import annotations

import importlib.metadata
import os
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

from peers.client import Driver, peer_python

SOURCE = "git+https://github.com/f1tenth/f1tenth_gym@main"
GYM = "0.26.2"  # installed beside f1tenth_gym (--no-deps): the last gym ...
SHARED = ("numpy", "numba", "llvmlite", "scipy", "pillow", "pyyaml")  # ... and our builds of these
DRIVER = Path(__file__).resolve().parent / "f1tenth_gym_driver.py"


def git(*cmd: str) -> str:
    env = dict(os.environ, GIT_TERMINAL_PROMPT="0")  # fail, not prompt, on a missing repository
    out = subprocess.run(["git", *cmd], capture_output=True, text=True, env=env, timeout=600)
    if out.returncode:
        raise RuntimeError(f"git {' '.join(cmd)}: {out.stderr.strip()}")
    return out.stdout


def split_source(source: str) -> tuple[str, str]:
    """(repository, ref) of `git+URL@ref` or `PATH@ref`; the ref defaults to main."""
    source = source.removeprefix("git+")
    repo, at, ref = source.rpartition("@")
    if not at or "/" in ref or ":" in ref:  # no ref, or the @ of the URL itself (git@host:...)
        return source, "main"
    return repo, ref


def f1tenth_gym_python(source: str) -> tuple[Path, dict]:
    """The interpreter of the f1tenth_gym environment, created (once per commit) from `source`,
    and what it holds: f1tenth_gym's commit and the versions pinned beside it."""
    repo, ref = split_source(source)
    local = Path(repo).expanduser().exists()
    if local:
        commit = git("-C", repo, "rev-parse", "--verify", f"{ref}^{{commit}}").strip()
    else:
        found = git("ls-remote", repo, ref).split()
        if not found:
            raise RuntimeError(f"{repo} has no branch or tag {ref!r}")
        commit = found[0]
    want = {
        "f1tenth_gym": commit,
        "gym": GYM,
        **{name: importlib.metadata.version(name) for name in SHARED},
        "python": f"{sys.version_info.major}.{sys.version_info.minor}",
    }

    def install(pip: list[str]) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            gitdir = repo
            if not local:  # a shallow bare clone of the ref to archive from
                gitdir = f"{tmp}/repo.git"
                git("clone", "-q", "--bare", "--depth", "1", "--branch", ref, repo, gitdir)
            # setup.py and the package's Python files, all it installs (no package data)
            git("-C", gitdir, "archive", "-o", f"{tmp}/src.tar", commit, "setup.py", "gym/*.py")
            with tarfile.open(f"{tmp}/src.tar") as tar:
                tar.extractall(f"{tmp}/src", filter="data")
            subprocess.run([*pip, "--no-deps", f"{tmp}/src"], check=True)
        pins = [f"{name}=={want[name]}" for name in ("gym", *SHARED)]
        subprocess.run([*pip, *pins], check=True)

    return peer_python("f1tenth_gym", want, install), want


class F1tenthGym(Driver):
    """The driver subprocess on one map: its description, then scans and timed runs on request."""

    def __init__(
        self, python: Path, installed: dict, folder: Path, control_dt, args, wheelbase, agents=1
    ):
        self.installed = installed  # f1tenth_gym's commit and the versions beside it
        argv = ["--map", str(folder / "track"), "--centerline", str(folder / "centerline.npz")]
        argv += ["--agents", str(agents)]
        argv += ["--control-dt", str(control_dt), "--speed", str(args.speed)]
        argv += ["--lookahead", str(args.lookahead), "--wheelbase", str(wheelbase)]
        super().__init__(python, DRIVER, argv)
