"""agent.actor_ema: a moving average of the actor's weights, theta_ema += rate (theta - theta_ema)
after each applied update, kept in checkpoints and driven with by agent.policy.actor=ema."""

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from f1exp.checkpoint import save_checkpoint
from f1exp.config import compose
from f1exp.dreamer import build_agent
from f1exp.learners.protocol import build_learner
from f1exp.sensors.observation import ObservationContract


def weights(module):
    return [p.detach().clone() for p in module.parameters()]


def make_agent(space, helpers, rate, seed=0):
    torch.manual_seed(seed)
    return build_agent(helpers.make_cfg(actor_ema__rate=rate), space, helpers.act_space)


def test_no_average_by_default_and_a_rate_outside_0_1_is_refused(space, helpers):
    assert build_agent(helpers.make_cfg(), space, helpers.act_space).actor_ema is None
    with pytest.raises(ValueError, match=r"agent.actor_ema.rate must be in \[0, 1\], got 1.5"):
        make_agent(space, helpers, 1.5)


def test_two_updates_move_the_average_by_the_hand_computed_lerp(space, helpers):
    rate = 0.25
    agent = make_agent(space, helpers, rate)
    start = weights(agent.ac.actor)
    assert all(torch.equal(e, s) for e, s in zip(weights(agent.actor_ema), start, strict=True))
    agent.train_step(helpers.random_batch(space, seed=1))
    after1 = weights(agent.ac.actor)
    agent.train_step(helpers.random_batch(space, seed=2))
    after2 = weights(agent.ac.actor)
    assert any(not torch.equal(a, s) for a, s in zip(after2, start, strict=True))
    for ema, s, a1, a2 in zip(weights(agent.actor_ema), start, after1, after2, strict=True):
        e1 = s + rate * (a1 - s)
        torch.testing.assert_close(ema, e1 + rate * (a2 - e1))


def test_a_skipped_update_leaves_the_average(space, helpers):
    agent = make_agent(space, helpers, 0.5)
    agent.train_step(helpers.random_batch(space, seed=1))
    before = weights(agent.actor_ema)
    batch = helpers.random_batch(space, seed=2)
    batch["reward"][0, 3] = float("nan")
    out = agent.train_step(batch)
    assert out["train/nonfinite_skips"] == 1.0
    assert all(torch.equal(a, b) for a, b in zip(weights(agent.actor_ema), before, strict=True))


def test_the_average_survives_a_checkpoint_and_starts_from_the_actor_of_one_without(space, helpers):
    agent = make_agent(space, helpers, 0.5)
    agent.train_step(helpers.random_batch(space, seed=1))
    state = agent.state_dict(with_optimizer=False)
    other = make_agent(space, helpers, 0.5, seed=3)
    other.load_state_dict(state)
    for a, b in zip(weights(other.actor_ema), weights(agent.actor_ema), strict=True):
        assert torch.equal(a, b)
    # a checkpoint trained without the average (init_from one, say): it starts as the actor
    plain = make_agent(space, helpers, 0.0).state_dict(with_optimizer=False)
    assert "actor_ema" not in plain
    other.load_state_dict(plain)
    for a, b in zip(weights(other.actor_ema), weights(other.ac.actor), strict=True):
        assert torch.equal(a, b)


def test_acting_with_the_average_reads_its_weights_and_not_the_actor_s(space, helpers):
    agent = make_agent(space, helpers, 1.0)  # rate 1: the average is the last actor
    with torch.no_grad():
        for p in agent.actor_ema.parameters():
            p.add_(torch.randn_like(p))
    obs = {k: torch.rand(3, *s.shape) for k, s in space.spaces.items()}
    first = torch.ones(3, dtype=torch.bool)
    torch.manual_seed(1)  # the same latent sample for both
    raw, _ = agent.policy(obs, agent.initial_state(3), first, explore=False)
    view = agent.acting_with("ema")
    torch.manual_seed(1)
    ema, state = view.policy(obs, agent.initial_state(3), first, explore=False)
    mean, _ = agent.actor_ema.dist(agent.wm.rssm.feat(state.deter, state.stoch))
    torch.testing.assert_close(ema, mean.clamp(-1.0, 1.0))
    assert not torch.equal(raw, ema)
    assert agent.acting_with("raw") is agent and view.wm is agent.wm  # nothing copied
    with pytest.raises(ValueError, match="agent.policy.actor must be one of"):
        agent.acting_with("best")
    with pytest.raises(ValueError, match="keeps no averaged actor"):
        make_agent(space, helpers, 0.0).acting_with("ema")


def test_a_checkpoint_drives_with_its_average_through_the_policy_config(tmp_path):
    from f1exp.agents.build import policy_context
    from f1exp.dreamer.policy import DreamerPolicy

    cfg = compose(["experiments=smoke", "agent=dreamer", "agent.actor_ema.rate=0.1"])
    contract = ObservationContract.from_env(cfg.env)
    actions = __import__("gymnasium").spaces.Box(-1.0, 1.0, (2,), np.float32)
    torch.manual_seed(0)
    learner = build_learner(cfg, contract.observation_space(), actions, "cpu")
    with torch.no_grad():  # an average unlike the actor, so the two drive differently
        for p in learner.agent.actor_ema.parameters():
            p.add_(torch.randn_like(p))
    path = tmp_path / "ema.pt"
    save_checkpoint(path, {"config": OmegaConf.to_container(cfg, resolve=True),
                           "agent": learner.state_dict(), "counters": {},
                           "contract": contract.to_dict()})  # fmt: skip
    obs = {k: np.full(s.shape, 0.5, np.float32) for k, s in contract.observation_space().items()}
    acts = {}
    for actor in ("raw", "ema"):
        policy = DreamerPolicy.from_checkpoint(
            policy_context(cfg), path=path, latent="mode", actor=actor
        )
        acts[actor] = policy.act(obs)
    assert not np.array_equal(acts["raw"], acts["ema"])
    # the live learner's periodic evaluation honours agent.policy.actor the same way
    learner.acting = OmegaConf.create({"latent": "mode", "action": "mean", "actor": "ema"})
    assert learner.policy().agent.ac.actor is learner.agent.actor_ema
