"""Every learner behind the learner protocol (f1exp/learners/protocol.py): driven by the trainer
on the smoke preset, its state round-tripped through a checkpoint file, its weights taken by
init_from, its best.pt evaluated by f1exp-eval."""

import json
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from f1exp.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from f1exp.config import compose
from f1exp.learners.protocol import Learner, build_learner
from f1exp.sensors.observation import ObservationContract

ACT = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
SB3 = ("sac", "ppo", "td3")


def smoke_overrides(agent, *overrides):
    return ["experiments=smoke", f"agent={agent}", "trainer.torch_threads=1", *overrides]


def smoke(agent, *overrides):
    return compose(smoke_overrides(agent, *overrides))


def space(cfg):
    return ObservationContract.from_env(cfg.env).observation_space()


def drive(learner, cfg, steps, rng, start=0):
    """`steps` vector-env steps of random observations and rewards, episodes ending now and
    then (terminal or cut), with the learner acting and updating as the trainer has it."""
    n, obs_space = int(cfg.trainer.num_envs), space(cfg)
    is_first, is_terminal = np.ones(n, bool), np.zeros(n, bool)
    for t in range(start, start + steps):
        obs = {k: rng.uniform(0, 1, (n, *s.shape)).astype(np.float32)
               for k, s in obs_space.spaces.items()}  # fmt: skip
        action = learner.act(obs, is_first)
        assert action.shape == (n, 2) and np.all(np.abs(action) <= 1.0)
        reward = np.where(is_first, 0.0, rng.normal(size=n)).astype(np.float32)
        step = {"action": action, "reward": reward, "is_first": is_first,
                "is_terminal": is_terminal}  # fmt: skip
        learner.observe({**obs, **step})
        learner.update((t + 1) * n)
        ended = is_terminal | (rng.uniform(size=n) < 0.05)  # a crash or a time-limit cut
        is_first, is_terminal = ended & ~is_first, (rng.uniform(size=n) < 0.05) & ~ended


def weights(learner):
    return {k: v.clone() for k, v in learner.state_dict()["policy"].items()}


@pytest.mark.parametrize("agent", SB3)
def test_a_checkpoint_round_trip_continues_with_the_same_weights_and_buffer(agent, tmp_path):
    """Save the learner (networks, optimisers, buffer, schedule) to a checkpoint file, read it
    back weights-only into a fresh learner: both then make the same updates."""
    cfg = smoke(agent, "trainer.train_after=20", "agent.algorithm.batch_size=16")
    if agent == "ppo":
        cfg.agent.algorithm.n_steps = 16  # x 2 envs: an update every 32 rows
    torch.manual_seed(0)
    first = build_learner(cfg, space(cfg), ACT, "cpu")
    assert isinstance(first, Learner)
    drive(first, cfg, 40, np.random.default_rng(0))
    assert first.state_dict()["updates"] > 0
    path = tmp_path / "learner.pt"
    save_checkpoint(path, {"config": {}, "agent": first.state_dict(), "counters": {},
                           "replay": first.run_state()})  # fmt: skip
    payload = load_checkpoint(path)
    second = build_learner(cfg, space(cfg), ACT, "cpu")
    second.load_state_dict(payload["agent"])
    second.load_run_state(payload["replay"])
    before = weights(first)
    assert all(torch.equal(before[k], v) for k, v in weights(second).items())
    rng_state = torch.get_rng_state()
    drive(first, cfg, 20, np.random.default_rng(1), start=40)
    torch.set_rng_state(rng_state)
    payload_rng = payload["replay"]["numpy_rng"]
    from f1exp.learners.sb3_model import set_numpy_rng_state

    set_numpy_rng_state(payload_rng)  # the draws the first learner made after its save
    drive(second, cfg, 20, np.random.default_rng(1), start=40)
    after = weights(first)
    assert not all(torch.equal(before[k], v) for k, v in after.items())  # it did learn on
    assert all(torch.equal(after[k], v) for k, v in weights(second).items())


def test_init_from_refuses_another_learners_weights(tmp_path):
    from f1exp.training.checkpoint import init_weights

    sac = smoke("sac")
    learner = build_learner(sac, space(sac), ACT, "cpu")
    path = tmp_path / "sac.pt"
    config = OmegaConf.to_container(sac, resolve=True)
    save_checkpoint(path, {"config": config, "agent": learner.state_dict(), "counters": {}})
    dreamer = smoke("dreamer")
    with pytest.raises(CheckpointError, match="agent=sac"):
        init_weights(path, dreamer, build_learner(dreamer, space(dreamer), ACT, "cpu"))
    again = build_learner(sac, space(sac), ACT, "cpu")
    assert init_weights(path, sac, again)["env_steps"] == 0
    assert all(torch.equal(learner.state_dict()["policy"][k], v)
               for k, v in again.state_dict()["policy"].items())  # fmt: skip


def train(cfg, run_dir):
    from f1exp.training.trainer import train as run

    return run(cfg, run_dir)


SHORT = ["trainer.steps=200", "trainer.prefill_steps=100", "trainer.eval_every=200",
         "trainer.checkpoint_every=200", "trainer.train_after=50"]  # fmt: skip


@pytest.mark.parametrize(
    "agent",
    ["sac", pytest.param("ppo", marks=pytest.mark.integration),
     pytest.param("dreamer", marks=pytest.mark.integration)],
)  # fmt: skip
def test_the_trainer_drives_each_learner(agent, tmp_path):
    """A short training per learner: updates, TensorBoard losses, evaluation, best.pt."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    extra = ["agent.algorithm.n_steps=32"] if agent == "ppo" else []
    extra += ["trainer.train_ratio=16"] if agent == "dreamer" else []
    result = train(smoke(agent, *SHORT, *extra), tmp_path)
    assert result["step"] == 200 and result["updates"] > 0
    acc = EventAccumulator(str(tmp_path / "tb"))
    acc.Reload()
    tags = set(acc.Tags()["scalars"])
    assert {"episode/return", "eval/progress", "perf/updates_per_s"} <= tags
    assert any(t.startswith("loss/") for t in tags), tags
    best = torch.load(tmp_path / "best.pt", weights_only=True)
    assert "replay" not in best and "optimizer" not in best["agent"]
    assert (tmp_path / "checkpoint.pt").stat().st_size > 0


@pytest.mark.integration
@pytest.mark.parametrize("agent", ["sac", "ppo"])
def test_a_resumed_sb3_run_continues_from_its_step_and_weights(agent, tmp_path):
    """A resume at the run's own end writes back the same step, weights and buffer; one that
    goes further (f1exp-train resume=RUN trainer.steps=300) continues the counters."""
    extra = ["agent.algorithm.n_steps=32"] if agent == "ppo" else []
    overrides = smoke_overrides(agent, *SHORT, *extra)
    train(compose(overrides), tmp_path)
    # the run's command line, as f1exp-train's Hydra records it (a resume composes it again)
    (tmp_path / ".hydra").mkdir()
    (tmp_path / ".hydra" / "overrides.yaml").write_text(json.dumps(overrides))
    saved = load_checkpoint(tmp_path / "checkpoint.pt")
    train(compose([*overrides, f"resume={tmp_path}"]), tmp_path)  # nothing left to train
    again = load_checkpoint(tmp_path / "checkpoint.pt")
    assert again["counters"]["step"] == saved["counters"]["step"] == 200
    for part in ("agent", "replay"):
        a, b = saved[part], again[part]
        flat_a, flat_b = _flatten(a), _flatten(b)
        assert flat_a.keys() == flat_b.keys()
        for key, value in flat_a.items():
            if key.startswith("numpy_rng"):
                continue  # the final evaluation draws in between
            assert _same(value, flat_b[key]), f"{part}.{key} changed"
    cmd = [sys.executable, "-m", "f1exp.train", f"resume={tmp_path}", "trainer.steps=300"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    last = load_checkpoint(tmp_path / "checkpoint.pt")["counters"]
    assert last["step"] == 300 and last["updates"] > saved["counters"]["updates"]


def _same(a, b) -> bool:
    if not torch.is_tensor(a):
        return a == b
    if a.is_floating_point():  # a reward not yet arrived is NaN
        return a.shape == b.shape and torch.allclose(a, b, rtol=0, atol=0, equal_nan=True)
    return torch.equal(a, b)


def _flatten(tree, prefix=""):
    out = {}
    if isinstance(tree, dict):
        for k, v in tree.items():
            out.update(_flatten(v, f"{prefix}{k}."))
    elif isinstance(tree, list | tuple):
        for i, v in enumerate(tree):
            out.update(_flatten(v, f"{prefix}{i}."))
    else:
        out[prefix.rstrip(".")] = tree
    return out


@pytest.mark.integration
def test_f1exp_eval_drives_a_trained_sac(tmp_path):
    run_dir, out = tmp_path / "run", tmp_path / "eval"
    train(smoke("sac", *SHORT), run_dir)
    cmd = [sys.executable, "-m", "f1exp.evaluate", "agent=sac", "experiments=smoke",
           f"checkpoint={run_dir / 'best.pt'}", "eval.episodes=1", "device=cpu",
           "eval.render_png=false", f"hydra.run.dir={out}"]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    results = json.loads((out / "results.json").read_text())
    assert results["provenance"]["agent"] == "sac" and results["episodes"][0]["steps"] > 0
    best = torch.load(run_dir / "best.pt", weights_only=True)["evaluation"]
    # the same deterministic policy on the same track and seed: the same episode
    assert results["summary"]["mean_progress"] == pytest.approx(best["mean_progress"], rel=1e-5)


def test_the_learners_sweep_gives_every_learner_the_same_budget():
    from omegaconf import OmegaConf

    sweep = OmegaConf.load(Path(__file__).resolve().parents[2] / "sweeps" / "learners.yaml")
    params = sweep.hydra.sweeper.params
    assert params.agent.split(",") == ["dreamer", "sac", "ppo"] and params.seed == "0,1,2"
    for agent in params.agent.split(","):  # one budget for every learner
        trainer = compose(["sweeps=learners", f"agent={agent}"]).trainer
        assert (trainer.minutes, trainer.steps) == (sweep.trainer.minutes, sweep.trainer.steps)


def test_a_wall_clock_budget_ends_the_run_before_its_steps(tmp_path, monkeypatch):
    """trainer.minutes: the run stops at the first step past the budget, then evaluates and
    checkpoints as at the end of its steps, and says which budget ended it. The trainer's
    clock here advances 1 s each time it is read, so a 10 s budget lasts a few steps."""
    import f1exp.training.trainer as trainer

    class Clock:
        now = 0.0

        def time(self):
            self.now += 1.0
            return self.now

    monkeypatch.setattr(trainer, "time", Clock())
    result = train(smoke("sac", *SHORT, f"trainer.minutes={10 / 60}"), tmp_path)
    n = int(smoke("sac").trainer.num_envs)
    assert n <= result["step"] <= 10 * n and result["ended_by"] == "minutes"
    assert load_checkpoint(tmp_path / "checkpoint.pt")["counters"]["step"] == result["step"]
    monkeypatch.undo()
    done = train(smoke("sac", *SHORT, "trainer.minutes=600"), tmp_path / "steps")
    assert done["step"] == 200 and done["ended_by"] == "steps" and done["minutes"] < 600


def test_a_wall_clock_budget_must_be_positive(tmp_path):
    with pytest.raises(ValueError, match="trainer.minutes must be > 0"):
        train(smoke("sac", *SHORT, "trainer.minutes=0"), tmp_path)


def test_init_optimizer_takes_the_moments_and_count_from_a_full_checkpoint(tmp_path):
    from f1exp.training.checkpoint import init_weights

    cfg = smoke("dreamer", "trainer.train_after=40")
    first = build_learner(cfg, space(cfg), ACT, "cpu")
    drive(first, cfg, 24, np.random.default_rng(0))
    saved = first.state_dict()
    assert saved["optimizer"]["count"] > 0
    full, weights_only = tmp_path / "checkpoint.pt", tmp_path / "agent.pt"
    config = OmegaConf.to_container(cfg, resolve=True)
    save_checkpoint(full, {"config": config, "agent": saved, "counters": {}})
    save_checkpoint(weights_only, {"config": config, "agent": first.state_dict(False),
                                   "counters": {}})  # fmt: skip
    fresh = build_learner(cfg, space(cfg), ACT, "cpu")
    assert init_weights(full, cfg, fresh)["optimizer"] is False
    assert fresh.agent.opt.count == 0  # by default the optimiser starts afresh
    cfg.init_optimizer = True
    taken = build_learner(cfg, space(cfg), ACT, "cpu")
    assert init_weights(full, cfg, taken)["optimizer"] is True
    assert taken.agent.opt.count == saved["optimizer"]["count"]
    moments = zip(taken.agent.opt.nu, first.agent.opt.nu, strict=True)
    assert all(torch.equal(a, b) for a, b in moments)
    assert taken.agent.updates == 0  # the new run counts its own updates
    assert len(taken.replay) == 0  # init_replay is its own choice
    with pytest.raises(CheckpointError, match="init_optimizer=true.*weights alone"):
        init_weights(weights_only, cfg, build_learner(cfg, space(cfg), ACT, "cpu"))
    sac = smoke("sac")
    sac.init_optimizer = True
    sac_path = tmp_path / "sac.pt"
    learner = build_learner(sac, space(sac), ACT, "cpu")
    save_checkpoint(sac_path, {"config": OmegaConf.to_container(sac, resolve=True),
                               "agent": learner.state_dict(), "counters": {}})  # fmt: skip
    with pytest.raises(CheckpointError, match="agent=sac cannot"):
        init_weights(sac_path, sac, build_learner(sac, space(sac), ACT, "cpu"))


def test_init_replay_takes_the_replay_and_not_the_schedule(tmp_path):
    from f1exp.training.checkpoint import init_weights

    cfg = smoke("dreamer", "trainer.train_after=40")
    first = build_learner(cfg, space(cfg), ACT, "cpu")
    drive(first, cfg, 24, np.random.default_rng(0))
    path, config = tmp_path / "checkpoint.pt", OmegaConf.to_container(cfg, resolve=True)
    save_checkpoint(path, {"config": config, "agent": first.state_dict(), "counters": {},
                           "replay": first.run_state()})  # fmt: skip
    cfg.init_replay = True
    taken = build_learner(cfg, space(cfg), ACT, "cpu")
    assert init_weights(path, cfg, taken)["replay"] is True
    assert len(taken.replay) == len(first.replay) == 48
    assert taken.ratio.prev is None  # this run's own schedule, anchored at its first update
    assert taken.update(2).count == 1  # the replay already holds train_after steps
    del_replay = tmp_path / "no_replay.pt"
    save_checkpoint(del_replay, {"config": config, "agent": first.state_dict(), "counters": {}})
    with pytest.raises(CheckpointError, match="init_replay=true.*no replay"):
        init_weights(del_replay, cfg, build_learner(cfg, space(cfg), ACT, "cpu"))
