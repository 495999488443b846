"""The actor's two gradient estimators: what each loss trains."""

import pytest
import torch

from f1exp.dreamer import build_agent


def actor_loss_grads(space, helpers, actor_grad, repval_grad=False):
    """Backward of the actor-critic loss alone, on posterior states straight from the world
    model (not detached: the loss itself must keep the world model out)."""
    cfg = helpers.make_cfg(actor_grad=actor_grad, repval_grad=repval_grad)
    agent = build_agent(cfg, space, helpers.act_space, "cpu")
    with torch.no_grad():  # zero-initialised output layers would pass no gradient back at all
        for head in (agent.wm.reward, agent.ac.critic.net):
            head.out.weight.normal_(0.0, 0.1)
    batch = agent._to_device(helpers.random_batch(space, 2, 8))
    _, _, (deter, stoch, feat) = agent.wm.loss(batch)
    loss, _, _ = agent.ac.loss(agent.wm, deter, stoch, feat, batch)
    loss.backward()
    return agent


def wm_grad(agent) -> float:
    return sum(float(p.grad.abs().sum()) for p in agent.wm.parameters() if p.grad is not None)


@pytest.mark.parametrize("actor_grad", ["backprop", "reinforce"])
def test_actor_critic_loss_trains_actor_and_critic_but_never_the_world_model(
    space, helpers, actor_grad
):
    agent = actor_loss_grads(space, helpers, actor_grad)
    actor = [p.grad for p in agent.ac.actor.parameters()]
    assert any(g is not None and g.abs().sum() > 0 for g in actor)
    critic = [p.grad for p in agent.ac.critic.net.parameters()]
    assert any(g is not None and g.abs().sum() > 0 for g in critic)
    assert wm_grad(agent) == 0.0
    # The world model's parameters are trainable again after the frozen imagination.
    assert all(p.requires_grad for p in agent.wm.parameters())
    # The one path that may train the representation, the replayed-value loss with
    # repval_grad, does reach it: the check above would see a leak.
    assert wm_grad(actor_loss_grads(space, helpers, actor_grad, repval_grad=True)) > 0


def test_backprop_gradient_reaches_the_actor_through_the_dynamics(space, helpers):
    cfg = helpers.make_cfg(actor_grad="backprop")
    agent = build_agent(cfg, space, helpers.act_space, "cpu")
    with torch.no_grad():  # the reward head's output layer starts at zero: give it a slope
        for p in agent.wm.reward.parameters():
            p.normal_(0.0, 0.1)
    batch = agent._to_device(helpers.random_batch(space, 2, 8))
    _, _, (deter, stoch, _) = agent.wm.loss(batch)
    start = deter[:, 0].detach(), stoch[:, 0].detach()
    img_feat, *_ = agent.ac.imagine(agent.wm, *start, grad=True)
    reward = agent.wm.reward_mean(img_feat[1:]).sum()
    grads = torch.autograd.grad(reward, list(agent.ac.actor.parameters()), allow_unused=True)
    assert any(g is not None and g.abs().sum() > 0 for g in grads)
    # Without it the imagined states carry no gradient at all (the reference's stop-gradient).
    img_feat, *_ = agent.ac.imagine(agent.wm, *start, grad=False)
    assert not img_feat.requires_grad


def test_the_backprop_baseline_is_under_stop_gradient():
    """(R - sg(v)) / S: the return carries the actor's gradient, the baseline none (DreamerV3's
    first release differentiates its baseline; f1exp.dreamer.behavior.backprop_advantage)."""
    from f1exp.dreamer.behavior import backprop_advantage

    ret = torch.tensor([1.0, 2.0], requires_grad=True)
    baseline = torch.tensor([0.5, 0.5], requires_grad=True)
    (-backprop_advantage(ret, baseline, torch.tensor(2.0)).sum()).backward()
    assert torch.equal(ret.grad, torch.full((2,), -0.5))
    assert baseline.grad is None  # no path from the loss back to the baseline at all


def test_the_actor_critic_loss_passes_a_gradient_free_baseline(space, helpers, monkeypatch):
    """In the loss itself: the return handed to backprop_advantage is differentiable (the
    dynamics path), the critic's baseline is not."""
    from f1exp.dreamer import behavior

    seen = []
    real = behavior.backprop_advantage
    monkeypatch.setattr(
        behavior, "backprop_advantage", lambda r, b, s: seen.append((r, b)) or real(r, b, s)
    )
    actor_loss_grads(space, helpers, "backprop")
    (ret, baseline), *_ = seen
    assert ret.requires_grad and not baseline.requires_grad


@pytest.mark.parametrize("clip", [False, True])
def test_imagined_actions_reach_the_world_model_clipped_to_what_the_env_executes(
    space, helpers, monkeypatch, clip
):
    """agent.imag_action_clip: the model steps on the samples clipped to [-1, 1] (the env's
    clip), while the actor's draws themselves come back unclipped (REINFORCE's log-likelihood
    is of them); off, the model steps on the draws (the reference)."""
    cfg = helpers.make_cfg(actor_grad="backprop", imag_action_clip=str(clip).lower())
    agent = build_agent(cfg, space, helpers.act_space, "cpu")
    with torch.no_grad():  # mean tanh(3) ~ 0.995 and std ~ maxstd: about half the draws > 1
        out = agent.ac.actor.out
        out.weight.zero_()
        out.bias.fill_(3.0)
    stepped = []
    img_step = agent.wm.rssm._img_step
    monkeypatch.setattr(
        agent.wm.rssm, "_img_step", lambda d, s, a: (stepped.append(a), img_step(d, s, a))[1]
    )
    batch = agent._to_device(helpers.random_batch(space, 2, 8))
    _, _, (deter, stoch, _) = agent.wm.loss(batch)
    torch.manual_seed(0)
    _, actions, _ = agent.ac.imagine(agent.wm, deter[:, 0].detach(), stoch[:, 0].detach())
    fed = torch.stack(stepped)
    assert (actions > 1.0).float().mean() > 0.3  # the draws pass the bound
    want = actions.clamp(-1.0, 1.0) if clip else actions
    torch.testing.assert_close(fed, want)
