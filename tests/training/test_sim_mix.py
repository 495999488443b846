"""trainer.sims: training envs and periodic evaluation on several simulators at once."""

import numpy as np
import pytest

from f1exp.config import compose
from f1exp.envs.vector import make_vector_env
from f1exp.sim.mujoco_backend import MujocoBackend
from f1exp.sim.single_track import SingleTrackBackend
from f1exp.training.periodic_eval import PeriodicEvaluator
from f1exp.training.sim_mix import env_configs

ST = "f1exp.sim.single_track.SingleTrackBackend"
MJ = "f1exp.sim.mujoco_backend.MujocoBackend"


def test_without_sims_every_env_runs_sim():
    cfg = compose(["sim=mujoco"])
    assert [c.sim._target_ for c in env_configs(cfg, 3)] == [MJ, MJ, MJ]


def test_env_i_runs_the_i_th_sim_round_robin():
    cfg = compose(["sim=single_track", "trainer.sims=[single_track,mujoco]"])
    assert [c.sim._target_ for c in env_configs(cfg, 4)] == [ST, MJ, ST, MJ]


def test_a_sim_listed_twice_gets_twice_the_envs():
    cfg = compose(["sim=mujoco", "trainer.sims=[mujoco,single_track,mujoco,mujoco]"])
    assert [c.sim._target_ for c in env_configs(cfg, 4)] == [MJ, ST, MJ, MJ]


def test_the_listed_sim_that_is_sim_keeps_its_overrides_and_the_preset_tunes_the_other():
    cfg = compose(
        [
            "experiments=generalist",
            "sim=mujoco",
            "sim.timestep=0.0025",
            "trainer.sims=[mujoco,single_track]",
        ]
    )
    mujoco, single_track = env_configs(cfg, 2)
    assert mujoco.sim.timestep == 0.0025  # the command line's override kept
    # the generalist's sim_tuning reaches the single-track config that composition added
    assert single_track.sim.kinematic_below == 0.8 and single_track.sim._target_ == ST


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("[single_trak]", "trainer.sims: 'single_trak' is not a sim option"),
        ("[]", "trainer.sims must be null or a non-empty list"),
    ],
)
def test_bad_sims_say_what_is_wrong(value, message):
    with pytest.raises(ValueError, match=message):
        env_configs(compose([f"trainer.sims={value}"]), 2)


def test_a_vector_env_over_two_sims_steps_each_on_its_own():
    cfg = compose(["track=oval", "trainer.sims=[single_track,mujoco]"])
    envs = make_vector_env(cfg, 2, "none", configs=env_configs(cfg, 2))
    try:
        envs.reset(seed=0)
        for _ in range(3):
            obs, *_ = envs.step(np.zeros((2, 2), np.float32))
        sims = [type(e.unwrapped.sim) for e in envs.envs]
        assert sims == [SingleTrackBackend, MujocoBackend]
        assert all(np.isfinite(v).all() for v in obs.values())
    finally:
        envs.close()


def test_periodic_evaluation_drives_each_track_on_each_sim():
    cfg = compose(
        ["track=oval", "trainer.sims=[mujoco,single_track]", "trainer.eval.tracks=[train]"]
    )
    evaluator = PeriodicEvaluator(cfg, learner=None, run_dir=None)
    kinds = {name: type(env.unwrapped.sim) for name, env in evaluator.envs.items()}
    assert kinds == {"train": MujocoBackend, "train@single_track": SingleTrackBackend}


def test_periodic_evaluation_drives_a_sim_listed_twice_once():
    cfg = compose(
        ["track=oval", "trainer.sims=[mujoco,single_track,mujoco]", "trainer.eval.tracks=[train]"]
    )
    evaluator = PeriodicEvaluator(cfg, learner=None, run_dir=None)
    assert list(evaluator.envs) == ["train", "train@single_track"]
