"""Opponents in the single-car env: make_env with race.opponents gives car 0 of a race whose
other cars those drivers drive; it passes gymnasium's check_env and repeats with its seed."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import f1exp
from f1exp.envs.opponents import OpponentsEnv

OPPONENT = "race.opponents=[{agent: pure_pursuit, speed_scale: 0.9}]"


def make():
    return f1exp.make_env("track=oval", "sim=single_track", OPPONENT)


def test_the_opponents_env_passes_check_env():
    env = make()
    try:
        assert isinstance(env, OpponentsEnv) and len(env.race.possible_agents) == 2
        check_env(env, skip_render_check=True)
    finally:
        env.close()


def test_the_opponent_drives_and_the_learner_sees_the_race():
    env = make()
    try:
        obs, info = env.reset(seed=3)
        start = np.array(env.race.seats[1].sim.state.pose)
        assert env.observation_space.contains(obs) and info["position"] == 1
        still = env.learner.actions.to_action(0.0, env.learner.actions.v_min)
        for _ in range(25):  # 1 s, before it catches the crawling learner
            obs, reward, terminated, truncated, info = env.step(still)
        moved = np.hypot(*(np.array(env.race.seats[1].sim.state.pose)[:2] - start[:2]))
        assert moved > 0.5  # the pure pursuit opponent drove off from its grid slot
        assert "contacts" in info and isinstance(reward, float)
    finally:
        env.close()


@pytest.mark.integration
def test_f1exp_train_runs_against_opponents_unchanged(tmp_path):
    cmd = [sys.executable, "-m", "f1exp.train", "experiments=smoke", f"hydra.run.dir={tmp_path}",
           "trainer.torch_threads=1", "race.opponents=[{agent: ftg, speed_scale: 0.8}]",
           "trainer.steps=200", "trainer.prefill_steps=200", "trainer.eval_every=200",
           "trainer.train_after=1000000", "eval.episodes=1"]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "done: 200 env steps" in done.stderr + done.stdout
