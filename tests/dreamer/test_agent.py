import math

import numpy as np
import pytest
import torch

from f1exp.dreamer import build_agent, param_summary

REQUIRED = (
    "loss/world_model",
    "loss/actor",
    "loss/critic",
    "world_model/kl",
    "loss/reward",
    "loss/decoder",
    "actor/entropy",
    "return_scale",
    "train/nonfinite_skips",
)


def make_agent(space, helpers, seed=0, **overrides):
    torch.manual_seed(seed)
    return build_agent(helpers.make_cfg(**overrides), space, helpers.act_space)


def snapshot(agent):
    return [p.detach().clone() for p in agent.modules.parameters()] + [
        b.detach().clone() for b in agent.modules.buffers()
    ]


def test_policy_acts_with_the_actor_on_the_filtered_state(space, helpers):
    # std <= 0.2 around a mean near 0 (the actor's output layer starts at 0.01 scale): the
    # samples almost never reach the clip at +-1, so they show the normal itself.
    agent = make_agent(space, helpers, actor__maxstd=0.2)
    B = 2000
    obs = {k: torch.rand(B, *s.shape) for k, s in space.spaces.items()}
    first = torch.ones(B, dtype=torch.bool)
    action, state = agent.policy(obs, agent.initial_state(B), first, explore=False)
    assert state.deter.shape == (B, helpers.tiny_model["deter"])
    assert torch.equal(state.action, action)
    # explore=False: the actor's mean at the posterior state the step returned.
    mean, std = agent.ac.actor.dist(agent.wm.rssm.feat(state.deter, state.stoch))
    torch.testing.assert_close(action, mean.clamp(-1.0, 1.0))
    # explore=True: mean + std * eps with eps ~ N(0, 1).
    action, state = agent.policy(obs, agent.initial_state(B), first, explore=True)
    with torch.no_grad():
        mean, std = agent.ac.actor.dist(agent.wm.rssm.feat(state.deter, state.stoch))
    assert (action.abs() < 1.0).all()
    eps = (action - mean) / std
    # 4000 draws: standard errors 0.016 (mean) and 0.011 (std)
    assert abs(float(eps.mean())) < 0.06 and abs(float(eps.std()) - 1.0) < 0.05


def test_policy_reset_forgets_the_state(space, helpers):
    agent = make_agent(space, helpers)
    B = 3
    obs = {k: torch.rand(B, *s.shape) for k, s in space.spaces.items()}
    first = torch.tensor([True, False, True])
    _, state = agent.policy(obs, agent.initial_state(B), first, explore=True)
    _, state = agent.policy(obs, state, torch.zeros(B, dtype=torch.bool), explore=True)
    # After a reset the previous state is forgotten: same obs -> same action as from scratch.
    torch.manual_seed(5)
    a, _ = agent.policy(obs, state, torch.ones(B, dtype=torch.bool), explore=False)
    torch.manual_seed(5)
    b, _ = agent.policy(obs, agent.initial_state(B), torch.ones(B, dtype=torch.bool), explore=False)
    assert torch.equal(a, b)
    torch.manual_seed(5)
    c, _ = agent.policy(obs, state, torch.zeros(B, dtype=torch.bool), explore=False)
    assert not torch.equal(a, c)  # without the reset the old state does matter


def head_params(inp, out, units, layers):
    """Linear + RMSNorm scale per hidden layer, then the output Linear: counted by hand."""
    hidden = (inp * units + units + units) + (layers - 1) * (units * units + units + units)
    return hidden + units * out + out


def test_train_step_metrics_and_param_counts(space, helpers):
    agent = make_agent(space, helpers)
    metrics = agent.train_step(helpers.random_batch(space, 4, 16))
    assert set(REQUIRED) <= set(metrics)
    assert all(isinstance(v, float) and math.isfinite(v) for v in metrics.values())
    assert metrics["train/nonfinite_skips"] == 0.0 and metrics["train/updates"] == 1.0
    counts = agent.param_counts()
    m = helpers.tiny_model
    feat = m["deter"] + m["stoch"] * m["classes"]
    assert counts["actor"] == head_params(feat, 2 * 2, m["units"], 3)  # mean and std per action
    assert counts["critic"] == head_params(feat, 255, m["units"], 3)  # twohot bins
    # Every trainable parameter is in exactly one optimiser group; the slow critic, a copy of
    # the critic's size, is a target network and in none.
    trainable = sum(p.numel() for p in agent.modules.parameters() if p.requires_grad)
    assert sum(counts.values()) == trainable
    assert sum(p.numel() for p in agent.ac.critic.slow.parameters()) == counts["critic"]
    assert f"critic {counts['critic']:,}" in param_summary(agent)


def test_numpy_batch_from_the_replay_works(space, helpers):
    agent = make_agent(space, helpers)
    batch = {k: v.numpy() for k, v in helpers.random_batch(space, 2, 8).items()}
    assert math.isfinite(agent.train_step(batch)["loss/world_model"])


def test_poisoned_batch_leaves_weights_untouched(space, helpers):
    agent = make_agent(space, helpers, opt__warmup=0)
    batch = helpers.random_batch(space, 4, 16)
    agent.train_step(batch)
    before = snapshot(agent)
    moments = [t.clone() for t in agent.opt.nu + agent.opt.mu]
    poisoned = {k: v.clone() for k, v in batch.items()}
    poisoned["lidar"][1, 3, 7] = float("nan")
    metrics = agent.train_step(poisoned)
    assert metrics["train/nonfinite_skips"] == 1.0 and metrics["train/updates"] == 1.0
    assert all(torch.equal(a, b) for a, b in zip(before, snapshot(agent), strict=True))
    assert all(torch.equal(a, b) for a, b in zip(moments, agent.opt.nu + agent.opt.mu, strict=True))
    inf_reward = {k: v.clone() for k, v in batch.items()}
    inf_reward["reward"][0, 0] = float("inf")
    assert agent.train_step(inf_reward)["train/nonfinite_skips"] == 2.0
    assert agent.train_step(batch)["train/updates"] == 2.0  # a clean batch trains again


def test_state_dict_round_trip_gives_identical_outputs(space, helpers):
    agent = make_agent(space, helpers, seed=0, opt__warmup=0)
    batch = helpers.random_batch(space, 4, 16)
    for _ in range(2):
        agent.train_step(batch)
    other = make_agent(space, helpers, seed=123, opt__warmup=0)
    other.load_state_dict(agent.state_dict())
    obs = {k: torch.rand(2, *s.shape) for k, s in space.spaces.items()}
    first = torch.ones(2, dtype=torch.bool)
    outs = []
    for a in (agent, other):
        torch.manual_seed(7)
        action, _ = a.policy(obs, a.initial_state(2), first, explore=True)
        torch.manual_seed(7)
        metrics = a.train_step(batch)
        outs.append((action, metrics))
    assert torch.equal(outs[0][0], outs[1][0])
    skip = {"train/step_seconds"}
    assert {k: v for k, v in outs[0][1].items() if k not in skip} == {
        k: v for k, v in outs[1][1].items() if k not in skip
    }


def car_like_batch(B: int, T: int, beams: int, seed: int) -> dict:
    """A hidden heading phase advances with the steering action; the lidar is a smooth function
    of the phase (a corridor seen from a turning car), speed follows the speed action, reward is
    the speed, and an episode ends where the phase leaves its track."""
    rng = np.random.default_rng(seed)
    angles = np.linspace(-2.35, 2.35, beams)
    action = np.clip(np.cumsum(rng.normal(0, 0.3, (B, T, 2)), 1) * 0.3, -1, 1)
    phase = np.cumsum(0.2 * action[..., 0], 1) + rng.uniform(-1, 1, (B, 1))
    speed = 0.5 + 0.5 * np.concatenate([np.zeros((B, 1)), action[:, :-1, 1]], 1)
    lidar = 0.5 + 0.4 * np.cos(angles[None, None] - phase[..., None])
    is_first = np.zeros((B, T), bool)
    is_first[:, 0] = True
    return {
        "lidar": lidar.astype(np.float32),
        "speed": speed[..., None].astype(np.float32),
        "steering": action[..., :1].astype(np.float32),
        "prev_action": np.concatenate([np.zeros((B, 1, 2)), action[:, :-1]], 1).astype(np.float32),
        "action": action.astype(np.float32),
        "reward": speed.astype(np.float32),
        "is_first": is_first,
        "is_terminal": np.zeros((B, T), bool),
    }


def test_world_model_loss_falls_on_structured_data(space, helpers):
    # The actor-critic's imagination kept short (2 starts per sequence, 3 steps): this test
    # watches the world model's loss, not the behaviour learned on it.
    agent = make_agent(space, helpers, opt__warmup=0, opt__lr=1e-3, imag_last=2, imag_length=3)
    batch = car_like_batch(8, 32, 108, seed=0)
    first = agent.train_step(batch)
    losses = [agent.train_step(batch)["loss/world_model"] for _ in range(60)]
    assert np.mean(losses[-5:]) < 0.7 * first["loss/world_model"]
    held_out = car_like_batch(8, 32, 108, seed=1)
    with torch.no_grad():
        loss = agent.wm.loss(agent._to_device(held_out))[0].item()
    assert loss < 0.8 * first["loss/world_model"]  # it learned the structure, not the batch


# Reference configs.yaml: size1m = rssm {deter 512, hidden 64, classes 4}, units 64;
# size12m = rssm {deter 2048, hidden 256, classes 16}, units 256; 32 latents, 8 blocks.
REFERENCE_SIZES = {"size1m": (512, 64, 4, 64), "size12m": (2048, 256, 16, 256)}


@pytest.mark.parametrize("preset", ["cpu", "size1m", "size12m"])
def test_presets_build_with_their_sizes(space, helpers, preset):
    torch.manual_seed(0)
    agent = build_agent(helpers.make_cfg(preset), space, helpers.act_space)
    rssm, total = agent.wm.rssm, sum(agent.param_counts().values())
    shape = (rssm.deter, rssm.hidden, rssm.classes, agent.ac.actor.out.in_features)
    assert rssm.stoch == 32 and rssm.blocks == 8
    if preset == "cpu":
        assert 1_000_000 <= total <= 3_000_000  # the CPU default's brief: 1-3 M parameters
    else:
        assert shape == REFERENCE_SIZES[preset]


def test_bad_config_names_the_key(space, helpers):
    from hydra.errors import ConfigCompositionException

    from f1exp.config import compose

    with pytest.raises(ConfigCompositionException, match="imag_lenght"):
        compose(["agent.imag_lenght=15"])  # a typo on the command line
    cfg = helpers.make_cfg()
    del cfg.model["deter"]
    with pytest.raises(AttributeError, match="model.deter"):
        build_agent(cfg, space, helpers.act_space)
    cfg = helpers.make_cfg(compute_dtype="float16")
    with pytest.raises(ValueError, match="compute_dtype"):
        build_agent(cfg, space, helpers.act_space)
    cfg = helpers.make_cfg()
    cfg.encoder._target_ = "f1exp.dreamer.encoders.CNNEncoderNotYet"
    with pytest.raises(Exception, match="CNNEncoderNotYet"):
        build_agent(cfg, space, helpers.act_space)
