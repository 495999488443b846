"""Worker-process vector envs over the real RaceEnv: autoreset, threads, and failures."""

import os
import signal
import sys
import time

import cloudpickle
import gymnasium as gym
import numpy as np
import pytest

from f1exp.config import compose
from f1exp.envs.factory import build_env
from f1exp.envs.vector import THREAD_VARIABLES, WorkerError, WorkerVectorEnv, make_vector_env

# Env factories defined here travel to the spawned workers by value, not by module name.
cloudpickle.register_pickle_by_value(sys.modules[__name__])

# 0.4 s episodes (10 steps of 0.04 s) on the oval, no LiDAR noise: resets are reproducible.
OVERRIDES = ["sim=single_track", "track=oval", "env.lidar.noise_std=0.0", "env.time_limit=0.4"]


@pytest.fixture(scope="module")
def cfg():
    return compose(OVERRIDES)


class Probe(gym.Wrapper):
    """The real env, plus a report of the worker's thread settings and optional faults."""

    def __init__(self, env, fail_at=None, hang_at=None):
        super().__init__(env)
        self.fail_at, self.hang_at, self.steps = fail_at, hang_at, 0

    def step(self, action):
        self.steps += 1
        if self.steps == self.fail_at:
            raise RuntimeError(f"injected fault at step {self.steps}")
        if self.steps == self.hang_at:
            time.sleep(30.0)
        return self.env.step(action)

    def threads(self):
        torch = sys.modules.get("torch")
        report = {k: os.environ.get(k) for k in THREAD_VARIABLES}
        report["torch"] = torch.get_num_threads() if torch else None
        return report


def probes(cfg, **faults_of_worker_1):
    def make(i):
        return Probe(build_env(cfg), **(faults_of_worker_1 if i == 1 else {}))

    return [lambda i=i: make(i) for i in range(2)]


def workers(cfg, timeout=10.0, **faults):
    mode = gym.vector.AutoresetMode.NEXT_STEP
    return WorkerVectorEnv(
        probes(cfg, **faults), timeout, shared_memory=True, context="spawn", autoreset_mode=mode
    )


def test_two_workers_step_and_autoreset_like_in_process_envs(cfg):
    actions = np.tile(np.array([[0.05, 0.2], [-0.05, 0.6]], dtype=np.float32), (13, 1, 1))
    runs = {}
    for kind in ("none", "process"):
        envs = make_vector_env(cfg, 2, kind)
        first, _ = envs.reset(seed=3)
        steps = [envs.step(a) for a in actions]
        envs.close()
        runs[kind] = (first, steps)
    first, steps = runs["process"]
    truncated = np.array([s[3] for s in steps])
    rewards = np.array([s[1] for s in steps])
    assert truncated[9].all() and truncated.sum() == 2  # step 10 ends both 0.4 s episodes
    after = steps[10]  # next-step autoreset: the reset observation, reward 0, not done
    assert np.all(after[1] == 0.0) and not after[2].any() and not after[3].any()
    for key in first:
        np.testing.assert_array_equal(after[0][key], first[key])
    assert np.all(rewards[:10] != 0.0)
    # the worker processes compute exactly what the in-process envs compute
    sync_first, sync_steps = runs["none"]
    for key in first:
        np.testing.assert_array_equal(first[key], sync_first[key])
    for got, want in zip(steps, sync_steps, strict=True):
        for key in got[0]:
            np.testing.assert_array_equal(got[0][key], want[0][key])
        np.testing.assert_array_equal(got[1], want[1])


def test_workers_run_single_threaded(cfg):
    before = {k: os.environ.get(k) for k in THREAD_VARIABLES}
    envs = workers(cfg)
    try:
        for report in envs.call("threads"):
            assert all(report[k] == "1" for k in THREAD_VARIABLES)
            assert report["torch"] in (None, 1)
    finally:
        envs.close()
    assert {k: os.environ.get(k) for k in THREAD_VARIABLES} == before  # the parent's are kept


def test_a_raising_worker_is_named_with_its_exception(cfg):
    envs = workers(cfg, fail_at=2)
    envs.reset(seed=0)
    envs.step(np.zeros((2, 2), np.float32))
    with pytest.raises(WorkerError, match=r"env worker 1 raised RuntimeError: injected fault"):
        envs.step(np.zeros((2, 2), np.float32))
    assert envs.closed


@pytest.mark.integration  # SIGKILLs a worker process
def test_a_killed_worker_raises_within_seconds(cfg):
    envs = workers(cfg)
    envs.reset(seed=0)
    os.kill(envs.processes[1].pid, signal.SIGKILL)
    started = time.monotonic()
    with pytest.raises(WorkerError, match=r"env worker 1 \(pid \d+\) died with signal 9"):
        envs.step(np.zeros((2, 2), np.float32))
    assert time.monotonic() - started < 3.0
    assert envs.closed


@pytest.mark.integration  # waits out its 5 s timeout
def test_a_hanging_worker_times_out(cfg):
    # 5 s: room for a worker's reset on a loaded machine; the hung one never answers
    envs = workers(cfg, timeout=5.0, hang_at=1)
    envs.reset(seed=0)
    started = time.monotonic()
    with pytest.raises(WorkerError, match=r"env worker\(s\) \[1\] did not answer step within"):
        envs.step(np.zeros((2, 2), np.float32))
    assert time.monotonic() - started < 8.0


def test_vector_evaluation_repeats_sequential_episodes(cfg):
    from f1exp.agents.build import build_policy
    from f1exp.evaluation import run_episode, run_vector_episodes

    ftg = compose([*OVERRIDES, "agent=ftg", "env.time_limit=1.0"])
    envs = make_vector_env(ftg, 2, "none")
    policies = [build_policy(ftg, envs.single_observation_space) for _ in range(2)]
    got = run_vector_episodes(envs, policies, episodes_per_env=2, seed=7)
    envs.close()
    env, policy = build_env(ftg), policies[0]
    for i in range(2):
        want = [run_episode(env, policy, seed=7 + i), run_episode(env, policy, seed=None)]
        for g, w in zip(got[i], want, strict=True):
            assert g.steps == w.steps == 25
            np.testing.assert_array_equal(g.trajectory, w.trajectory)
            assert (g.progress, g.collision, g.laps) == (w.progress, w.collision, w.laps)


@pytest.mark.parametrize("kind", ["none", "process"])
def test_episode_records_carry_each_envs_domain_draw(kind):
    """randomize=...: the draw each env reports at reset reaches its episode's record through
    the vector env's info (what the trainer logs as domain/* and results.json holds)."""
    from f1exp.agents.build import build_policy
    from f1exp.evaluation import run_vector_episodes

    ftg = compose([*OVERRIDES, "agent=ftg", "randomize=generalist", "sim.kinematic_below=0.8"])
    singles = [build_env(ftg) for _ in range(2)]
    want = [e.reset(seed=7 + i)[1]["domain"] for i, e in enumerate(singles)]
    envs = make_vector_env(ftg, 2, kind)
    try:
        policies = [build_policy(ftg, envs.single_observation_space) for _ in range(2)]
        got = run_vector_episodes(envs, policies, 1, seed=7)
    finally:
        envs.close()
    assert [r[0].domain for r in got] == want
    assert want[0] != want[1] and set(want[0]) == set(ftg.randomize.ranges)
    assert "domain" in got[0][0].to_json()
