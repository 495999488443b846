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


def test_the_head_to_head_preset_races_a_pool_from_the_back_on_generated_circuits():
    """experiments=head_to_head composes (init_from the generalist, reward=race) and its env
    runs: the learner from the back of a two-car grid, one opponent of the pool per episode
    following each episode's new circuit."""
    from f1exp.config import compose
    from f1exp.envs.factory import build_env

    cfg = compose(["experiments=head_to_head"])
    assert cfg.init_from.endswith("experiments/results/generalist/agent.pt")
    assert "gap" in cfg.reward.terms and "overtake" in cfg.reward.terms
    env = build_env(cfg)
    try:
        assert isinstance(env, OpponentsEnv) and len(env.pools[0]) == 4
        drawn, lengths = set(), set()
        for seed in range(3):
            obs, info = env.reset(seed=seed)
            assert info["position"] == 2  # from the back
            drawn.add(id(env.opponents[0]))
            lengths.add(round(env.track.length, 3))
            for _ in range(10):
                obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
                assert set(info["reward_terms"]) >= {"gap", "overtake", "contact"}
                if terminated or truncated:
                    break
        assert len(lengths) == 3  # a new circuit each episode
        assert len(drawn) >= 2  # the pool's drivers take turns
    finally:
        env.close()


def test_a_checkpoint_opponent_drives_under_its_contract():
    from pathlib import Path

    from f1exp.config import REPO_ROOT

    agent = Path(REPO_ROOT) / "experiments" / "results" / "generalist" / "agent.pt"
    if not agent.is_file():
        pytest.skip("no shipped generalist in this checkout")
    env = f1exp.make_env("track=oval", "sim=single_track",
                         f"race.opponents=[{{agent: dreamer, checkpoint: '{agent}'}}]")  # fmt: skip
    try:
        assert env.learner.contract.v_max == 5.0  # the learner's car: the config's contract
        assert env.race.seats[1].contract.speed_scale == 8.0  # the generalist's
        env.reset(seed=0)
        straight = np.zeros(env.action_space.shape, np.float32)  # the learner's car: straight on
        for _ in range(25):
            *_, terminated, truncated, _ = env.step(straight)
            assert not (terminated or truncated)
        assert env.race.seats[1].laps.distance > 1.0  # it drove off
    finally:
        env.close()


def test_the_video_frame_shows_the_opponent_in_its_race_colour():
    from f1exp.sim.render import CAR, car_color

    env = f1exp.make_env("track=oval", "sim=single_track", OPPONENT, "eval.video_view=track",
                         render_mode="rgb_array")  # fmt: skip
    try:
        env.reset(seed=0)
        img = env.render()
        colours = {tuple(c) for c in img.reshape(-1, 3)}
        assert CAR in colours and car_color(1) in colours  # the learner red, car 1 blue
        # one car's box covers about as many pixels as the other's
        count = [int(np.all(img == c, axis=-1).sum()) for c in (CAR, car_color(1))]
        assert min(count) > 0.5 * max(count)
    finally:
        env.close()
