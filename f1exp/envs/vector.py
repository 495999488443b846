"""N racing envs stepped together: in this process, or one worker process each.

Threads: the machine's cores are shared on purpose between the trainer and the env workers.
Every worker process starts with OMP/MKL/OpenBLAS/NumExpr pinned to 1 thread (the variables are
set in the environment the workers are spawned with, so they hold before numpy or torch load)
and calls torch.set_num_threads(1) if torch is loaded. The trainer's rule (f1exp.training.trainer):

- collection and updates take turns (step, wait, then update): torch may use every core;
- workers step while the trainer updates (step_async before, step_wait after an update):
  `torch_threads_beside_workers(cores, workers)` = cores - workers, at least 1.

Info: a vector env passes on only VECTOR_INFO_KEYS of each env's info (what the trainer and
the evaluator read); the 1080-beam `scan` and the reward breakdown stay with the env. Merging
every key into the vector info dict (gymnasium's `_add_info`, per key and env) and pickling the
scan through the worker pipe cost the parent about as much as stepping an env.

Failures: a worker that raises, dies (e.g. SIGKILL) or stops answering for `timeout` seconds
makes step/reset raise `WorkerError` naming the worker, the exception and its traceback;
the vector env is then closed (remaining workers terminated), never left hanging.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import time
from contextlib import contextmanager
from functools import partial

import gymnasium as gym
from gymnasium.vector.async_vector_env import AsyncState
from omegaconf import DictConfig

from f1exp.envs.factory import build_env

VECTOR_INFO_KEYS = (
    "pose",
    "speed",
    "progress",
    "total_progress",
    "lap",
    "lap_times",
    "collision",
    "wrong_way",
    "time",
    "time_limit",
    "end_reason",
    "domain",
)
WORKER_TIMEOUT = 60.0  # s a worker may take for one step or reset (a reset may build a track)
DEATH_GRACE = 1.0  # s to wait for a worker whose pipe closed to be reaped (to name its signal)
THREAD_VARIABLES = (
    "OMP_NUM_THREADS",
    "MKL_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "NUMEXPR_NUM_THREADS",
    "VECLIB_MAXIMUM_THREADS",
)


class WorkerError(RuntimeError):
    """An env worker process failed; the message names the worker and the cause."""


def info_row(info: dict, i: int) -> dict:
    """Env i's VECTOR_INFO_KEYS from a vector env's info. `domain` (a dict per env) arrives as
    a dict of arrays with gymnasium's `_name` masks: it comes back as env i's plain dict."""
    row = {k: info[k][i] for k in VECTOR_INFO_KEYS if k != "domain"}
    domain = info["domain"]
    row["domain"] = {
        k: v[i].item() for k, v in domain.items() if not k.startswith("_") and domain[f"_{k}"][i]
    }
    return row


def torch_threads_beside_workers(cores: int, workers: int) -> int:
    """Torch threads for updates that run while `workers` env processes step: one core each."""
    return max(1, int(cores) - int(workers))


class InfoKeys(gym.Wrapper):
    """The env with its info cut down to `keys` (missing keys are an error, not a silent gap)."""

    def __init__(self, env: gym.Env, keys: tuple[str, ...]) -> None:
        super().__init__(env)
        self.keys = tuple(keys)

    def _cut(self, info: dict) -> dict:
        return {k: info[k] for k in self.keys}

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        return obs, self._cut(info)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        return obs, reward, terminated, truncated, self._cut(info)


def _make(cfg: DictConfig, seed_offset: int, in_worker: bool = False):
    if in_worker:
        # Ctrl-C reaches the whole process group: the trainer stops cleanly and closes its
        # workers itself (f1exp.training.stop), so they must not die of it first.
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        if "torch" in sys.modules:
            sys.modules["torch"].set_num_threads(1)
    env = build_env(cfg)
    env.action_space.seed(int(cfg.seed) + seed_offset)
    return InfoKeys(env, VECTOR_INFO_KEYS)


@contextmanager
def _single_threaded_children():
    """Spawned children copy os.environ at start: pin their thread pools before any import."""
    saved = {k: os.environ.get(k) for k in THREAD_VARIABLES}
    os.environ.update({k: "1" for k in THREAD_VARIABLES})
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


class WorkerVectorEnv(gym.vector.AsyncVectorEnv):
    """AsyncVectorEnv with a timeout on every step/reset and errors that name the worker."""

    def __init__(self, env_fns, timeout: float, **kwargs) -> None:
        if not timeout > 0:
            raise ValueError(f"trainer.worker_timeout must be > 0 s, got {timeout}")
        self.timeout = float(timeout)
        with _single_threaded_children():
            super().__init__(env_fns, **kwargs)

    def reset_async(self, *args, **kwargs):
        return self._guard("reset", super().reset_async, *args, **kwargs)

    def reset_wait(self, timeout: float | None = None):
        wait = self.timeout if timeout is None else timeout
        return self._guard("reset", super().reset_wait, wait)

    def step_async(self, actions):
        return self._guard("step", super().step_async, actions)

    def step_wait(self, timeout: float | None = None):
        wait = self.timeout if timeout is None else timeout
        return self._guard("step", super().step_wait, wait)

    def _guard(self, what: str, call, *args, **kwargs):
        try:
            return call(*args, **kwargs)
        except WorkerError:
            raise
        except multiprocessing.TimeoutError:
            silent = [i for i, p in enumerate(self.parent_pipes) if p is None or not p.poll()]
            self._fail(f"env worker(s) {silent} did not answer {what} within {self.timeout} s")
        except (EOFError, BrokenPipeError, ConnectionResetError) as err:
            self._fail(f"during {what}: {self._dead_workers() or type(err).__name__}")

    def _dead_workers(self) -> str:
        # A killed child closes its pipe an instant before it can be reaped: wait a little.
        deadline = time.monotonic() + DEATH_GRACE
        while True:
            dead = [(i, p) for i, p in enumerate(self.processes) if p.exitcode is not None]
            if dead or time.monotonic() > deadline:
                break
            time.sleep(0.01)
        return "; ".join(
            f"env worker {i} (pid {p.pid}) died with "
            + (f"signal {-p.exitcode}" if p.exitcode < 0 else f"exit code {p.exitcode}")
            for i, p in dead
        )

    def _raise_if_errors(self, successes) -> None:
        if all(successes):
            return
        reports = []
        for _ in range(len(successes) - sum(successes)):
            index, exctype, value, trace = self.error_queue.get()
            reports.append(f"env worker {index} raised {exctype.__name__}: {value}\n{trace}")
        self._fail("\n".join(reports))

    def _fail(self, message: str) -> None:
        self._state = AsyncState.DEFAULT
        try:
            self.close(terminate=True)
        except Exception:  # noqa: BLE001 - the worker's error is the one to report
            pass
        raise WorkerError(message)


def make_vector_env(
    cfg: DictConfig,
    num_envs: int,
    workers: str,
    timeout: float | None = None,
    configs: list[DictConfig] | None = None,
) -> gym.vector.VectorEnv:
    """Gymnasium vector env with next-step autoreset: the step after an episode's last step
    returns the new episode's first observation (reward 0), which is exactly the is_first
    convention of the replay buffer.

    workers = "none" steps every env in this process; "process" gives each its own process
    (shared-memory observations, spawned), for multi-core machines. `timeout` (s) bounds every
    worker step/reset: `trainer.worker_timeout` if set, else WORKER_TIMEOUT. `configs`, one per
    env, replaces `cfg` for each (f1exp.training.sim_mix: envs on different simulators).
    """
    if num_envs < 1:
        raise ValueError(f"trainer.num_envs must be >= 1, got {num_envs}")
    if configs is None:
        configs = [cfg] * num_envs
    if len(configs) != num_envs:
        raise ValueError(f"{len(configs)} env configs for trainer.num_envs={num_envs}")
    mode = gym.vector.AutoresetMode.NEXT_STEP
    if workers == "none":
        fns = [partial(_make, c, i) for i, c in enumerate(configs)]
        return gym.vector.SyncVectorEnv(fns, autoreset_mode=mode)
    if workers == "process":
        if timeout is None:
            timeout = float(cfg.get("trainer", {}).get("worker_timeout", WORKER_TIMEOUT))
        fns = [partial(_make, c, i, True) for i, c in enumerate(configs)]
        return WorkerVectorEnv(
            fns, timeout, shared_memory=True, context="spawn", autoreset_mode=mode
        )
    raise ValueError(f"trainer.workers must be 'none' or 'process', got {workers!r}")
