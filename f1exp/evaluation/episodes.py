"""Evaluation episodes: drive a policy in one env, or N policies side by side in a vector env.

In a vector env, env i runs its episodes back to back with its own policy (policies keep
per-episode state, so one instance per env); the vector env must use next-step autoreset
(f1exp.envs.vector): the step after an episode's last one returns the next episode's first
observation and ignores the action. A policy that reads the pose (Policy.uses_pose) gets the
env's info["pose"] with each observation.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from f1exp.agents.policy import Policy, with_pose
from f1exp.envs.vector import info_row  # what a vector env passes on, per env
from f1exp.evaluation.record import EpisodeResult, episode_record


def run_episode(env, policy: Policy, seed: int | None = None) -> EpisodeResult:
    obs, info = env.reset(seed=seed)
    policy.reset()
    infos, total = [info], 0.0
    terminated = truncated = False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = env.step(
            policy.act(with_pose(policy, obs, info["pose"]))
        )
        infos.append(info)
        total += float(reward)
    return episode_record(infos, total)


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
    rows = [[info_row(infos, i)] for i in range(n)]
    returns = [0.0] * n
    restarting = [False] * n
    for p in policies:
        p.reset()
    idle = np.zeros(envs.single_action_space.shape, dtype=envs.single_action_space.dtype)
    while any(len(r) < episodes_per_env for r in results):
        actions = np.stack(
            [
                policies[i].act(
                    with_pose(policies[i], {k: v[i] for k, v in obs.items()}, infos["pose"][i])
                )
                if len(results[i]) < episodes_per_env and not restarting[i]
                else idle
                for i in range(n)
            ]
        )
        obs, reward, terminated, truncated, infos = envs.step(actions)
        for i in range(n):
            row = info_row(infos, i)
            if restarting[i]:  # this step was the autoreset: a new episode's first observation
                restarting[i] = False
                rows[i], returns[i] = [row], 0.0
                policies[i].reset()
                continue
            rows[i].append(row)
            returns[i] += float(reward[i])
            if terminated[i] or truncated[i]:
                if len(results[i]) < episodes_per_env:
                    results[i].append(episode_record(rows[i], returns[i]))
                restarting[i] = True
    return results
