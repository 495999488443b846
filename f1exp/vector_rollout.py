"""Evaluation episodes on a vector env: N envs (e.g. worker processes) driven side by side.

The vector counterpart of `f1exp.rollout.run_episode`, with the same EpisodeResult per episode.
Env i runs its episodes back to back with its own policy (policies keep per-episode state, so
one instance per env); the vector env must use next-step autoreset (f1exp.vector): the step
after an episode's last one returns the next episode's first observation and ignores the action.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from f1exp.agents.policy import Policy
from f1exp.rollout import EpisodeResult
from f1exp.vector import VECTOR_INFO_KEYS as KEYS  # what a vector env passes on


def _result(info_rows: list[dict], steps: int) -> EpisodeResult:
    last = info_rows[-1]
    return EpisodeResult(
        laps=int(last["lap"]),
        lap_times=[float(t) for t in last["lap_times"]],
        collision=bool(last["collision"]),
        progress=float(last["total_progress"]),
        steps=steps,
        wrong_way=bool(last["wrong_way"]),
        time=float(last["time"]),
        trajectory=np.asarray([r["pose"][:2] for r in info_rows]),
        speeds=np.asarray([r["speed"] for r in info_rows]),
    )


def run_vector_episodes(
    envs, policies: Sequence[Policy], episodes_per_env: int, seed: int | None = None
) -> list[list[EpisodeResult]]:
    """`episodes_per_env` episodes in each of the vector env's envs; results[i] is env i's.

    The first reset uses seeds seed, seed + 1, ... (later episodes continue each env's own
    random stream, as autoreset does)."""
    n = envs.num_envs
    if len(policies) != n:
        raise ValueError(f"need one policy per env: {n} envs, {len(policies)} policies")
    if episodes_per_env < 1:
        raise ValueError(f"episodes_per_env must be >= 1, got {episodes_per_env}")
    obs, infos = envs.reset(seed=None if seed is None else [seed + i for i in range(n)])
    results: list[list[EpisodeResult]] = [[] for _ in range(n)]
    rows = [[{k: infos[k][i] for k in KEYS}] for i in range(n)]
    steps = [0] * n
    restarting = [False] * n
    for p in policies:
        p.reset()
    idle = np.zeros(envs.single_action_space.shape, dtype=envs.single_action_space.dtype)
    while any(len(r) < episodes_per_env for r in results):
        actions = np.stack(
            [
                policies[i].act({k: v[i] for k, v in obs.items()})
                if len(results[i]) < episodes_per_env and not restarting[i]
                else idle
                for i in range(n)
            ]
        )
        obs, _, terminated, truncated, infos = envs.step(actions)
        for i in range(n):
            row = {k: infos[k][i] for k in KEYS}
            if restarting[i]:  # this step was the autoreset: a new episode's first observation
                restarting[i] = False
                rows[i], steps[i] = [row], 0
                policies[i].reset()
                continue
            rows[i].append(row)
            steps[i] += 1
            if terminated[i] or truncated[i]:
                if len(results[i]) < episodes_per_env:
                    results[i].append(_result(rows[i], steps[i]))
                restarting[i] = True
    return results
