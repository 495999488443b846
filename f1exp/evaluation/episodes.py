"""Evaluation episodes: drive a policy in one env, or N policies side by side in a vector env.

Seeds: episode k of an evaluation with seed S runs with `episode_seed(S, k)` = S + k, for its env
reset (start, LiDAR noise, randomised domain, track) and its policy's own draws
(`Policy.seed`), in one env and in a vector env alike: the same evaluation gives the same
episodes however it is run.

In a vector env, env i runs episodes i, i + N, i + 2N, ... back to back with its own policy
(policies keep per-episode state, so one instance per env). After an episode ends, its env is
reset at once with the next episode's seed (`reset_mask`), so the vector env's own seedless
autoreset never starts an episode that is recorded. A policy that reads the pose
(Policy.uses_pose) gets the env's info["pose"] with each observation.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from f1exp.agents.policy import Policy, with_pose
from f1exp.envs.vector import info_row  # what a vector env passes on, per env
from f1exp.evaluation.record import EpisodeResult, episode_record


def episode_seed(seed: int, k: int) -> int:
    """The seed of episode k of an evaluation seeded `seed`."""
    return int(seed) + int(k)


def start_policy(policy: Policy, seed: int | None) -> None:
    """A new episode for the policy: its draws seeded (when a seed is given), its state reset."""
    if seed is not None:
        policy.seed(seed)
    policy.reset()


def run_episode(env, policy: Policy, seed: int | None = None) -> EpisodeResult:
    obs, info = env.reset(seed=seed)
    start_policy(policy, seed)
    infos, total = [info], 0.0
    terminated = truncated = False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = env.step(
            policy.act(with_pose(policy, obs, info["pose"]))
        )
        infos.append(info)
        total += float(reward)
    return episode_record(infos, total, seed=seed)


def run_vector_episodes(
    envs, policies: Sequence[Policy], episodes_per_env: int, seed: int | None = None
) -> list[list[EpisodeResult]]:
    """`episodes_per_env` episodes in each of the vector env's envs; results[i] is env i's,
    results[i][j] is episode i + j N of the evaluation (seed `episode_seed(seed, i + j N)`;
    with seed None, unseeded)."""
    n = envs.num_envs
    if len(policies) != n:
        raise ValueError(f"need one policy per env: {n} envs, {len(policies)} policies")
    if episodes_per_env < 1:
        raise ValueError(f"episodes_per_env must be >= 1, got {episodes_per_env}")

    def seed_of(i: int, j: int) -> int | None:
        return None if seed is None else episode_seed(seed, i + j * n)

    seeds = [seed_of(i, 0) for i in range(n)]
    obs, infos = envs.reset(seed=seeds)
    results: list[list[EpisodeResult]] = [[] for _ in range(n)]
    rows = [[info_row(infos, i)] for i in range(n)]
    returns = [0.0] * n
    for i, p in enumerate(policies):
        start_policy(p, seeds[i])
    idle = np.zeros(envs.single_action_space.shape, dtype=envs.single_action_space.dtype)
    running = [True] * n
    while any(running):
        actions = np.stack(
            [
                policies[i].act(
                    with_pose(policies[i], {k: v[i] for k, v in obs.items()}, rows[i][-1]["pose"])
                )
                if running[i]
                else idle
                for i in range(n)
            ]
        )
        obs, reward, terminated, truncated, infos = envs.step(actions)
        ended = np.zeros(n, dtype=bool)
        for i in range(n):
            if not running[i]:
                continue  # done: the vector env may autoreset it, nothing is recorded
            rows[i].append(info_row(infos, i))
            returns[i] += float(reward[i])
            if terminated[i] or truncated[i]:
                results[i].append(episode_record(rows[i], returns[i], seed=seeds[i]))
                running[i] = len(results[i]) < episodes_per_env
                ended[i] = running[i]
        if ended.any():  # the next episodes, each started with its own seed
            for i in np.flatnonzero(ended):
                seeds[i] = seed_of(i, len(results[i]))
            reset_seeds = [seeds[i] if ended[i] else None for i in range(n)]
            obs, infos = envs.reset(seed=reset_seeds, options={"reset_mask": ended})
            for i in np.flatnonzero(ended):
                rows[i], returns[i] = [info_row(infos, i)], 0.0
                start_policy(policies[i], seeds[i])
    return results
