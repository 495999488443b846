"""DreamerV3's update, pinned term by term: each quantity recomputed here in float64 numpy from
the paper's / reference code's formulas (danijar/dreamerv3 rssm.py `_core`, agent.py
`imag_loss`, `repl_loss`, `lambda_return`) on small fixed inputs, against what the agent
computes. Only the networks' forward passes are shared; every formula is written out again."""

import numpy as np
import pytest
import torch
from torch import nn

from f1exp.dreamer import build_agent
from f1exp.dreamer.transforms import TwoHot


def np64(x) -> np.ndarray:
    return x.detach().double().numpy()


def rms_norm(x, weight, eps):
    return x / np.sqrt(np.mean(x**2, -1, keepdims=True) + eps) * weight


def silu(x):
    return x / (1.0 + np.exp(-x))


def sigmoid(x):
    return 1.0 / (1.0 + np.exp(-x))


def layer(module, x, eps):
    """Linear -> RMSNorm -> SiLU of an RSSM Layer, by hand."""
    y = x @ np64(module.linear.weight).T + np64(module.linear.bias)
    return silu(rms_norm(y, np64(module.norm.weight), eps))


def twohot_probs(target: float, bins: np.ndarray) -> np.ndarray:
    """The twohot vector by hand: weights on the two bins around the target, linear in it."""
    probs = np.zeros(len(bins))
    t = min(max(float(target), bins[0]), bins[-1])
    k = min(int(np.searchsorted(bins, t, side="right")) - 1, len(bins) - 2)
    w = (bins[k + 1] - t) / (bins[k + 1] - bins[k])
    probs[k], probs[k + 1] = w, 1.0 - w
    return probs


def twohot_ce(logits: np.ndarray, targets: np.ndarray, bins: np.ndarray) -> np.ndarray:
    """-sum_i twohot(target)_i log softmax(logits)_i, per row."""
    lse = np.log(np.exp(logits - logits.max(-1, keepdims=True)).sum(-1)) + logits.max(-1)
    logp = logits - lse[..., None]
    flat_t, flat_lp = targets.reshape(-1), logp.reshape(-1, logp.shape[-1])
    out = [-(twohot_probs(t, bins) @ lp) for t, lp in zip(flat_t, flat_lp, strict=True)]
    return np.array(out).reshape(targets.shape)


def symexp_bins(bins: int, limit: float) -> np.ndarray:
    grid = np.linspace(-limit, limit, bins)
    return np.sign(grid) * np.expm1(np.abs(grid))


def test_twohot_loss_of_several_targets_against_a_numpy_cross_entropy():
    th = TwoHot(255, 20.0)
    bins = symexp_bins(255, 20.0)
    logits = torch.randn(6, 255, dtype=torch.float64)
    a = torch.tensor([0.3, -2.0, 40.0, 0.0, 1e9, -7.5])
    b = torch.tensor([5.0, 0.01, -40.0, 3.0, 2.0, -1e9])
    lp = torch.log_softmax(logits, -1).numpy()
    expected = [
        -(twohot_probs(a[i], bins) @ lp[i]) - 0.5 * (twohot_probs(b[i], bins) @ lp[i])
        for i in range(6)
    ]
    both = th.loss(logits.float(), a, b, scales=(1.0, 0.5))
    np.testing.assert_allclose(both.numpy(), expected, rtol=1e-5)


def agent_for(space, helpers, **overrides):
    torch.manual_seed(0)
    return build_agent(helpers.make_cfg(**overrides), space, helpers.act_space)


# ----- the sequence model ---------------------------------------------------------------------


def test_block_gru_step_matches_the_reference_core(space, helpers):
    """deter' = u * tanh(r * c) + (1 - u) * deter, [r, c, u] = block-linear(hidden) per block,
    r = sigmoid(.), u = sigmoid(. - 1); hidden = SiLU(RMSNorm(block-linear([deter_g, x]))),
    x = the three input layers of deter, stoch and action / max(1, |action|)."""
    agent = agent_for(space, helpers)
    rssm, eps = agent.wm.rssm, agent.cfg.norm_eps
    gen = torch.Generator().manual_seed(3)
    N, D, g = 5, rssm.deter, rssm.blocks
    k = D // g
    deter = torch.randn(N, D, generator=gen)
    stoch = torch.softmax(torch.randn(N, rssm.stoch, rssm.classes, generator=gen), -1)
    action = torch.randn(N, 2, generator=gen) * 2  # some beyond [-1, 1]: the embedding rescales
    with torch.no_grad():
        got = rssm.core(deter, stoch, rssm.embed_action(action))

    a = np64(action)
    x = np.concatenate(
        [
            layer(rssm.in_deter, np64(deter), eps),
            layer(rssm.in_stoch, np64(stoch).reshape(N, -1), eps),
            layer(rssm.in_action, a / np.maximum(1.0, np.abs(a)), eps),
        ],
        -1,
    )
    d = np64(deter)
    w_block, w_shared = np64(rssm.hid_block.weight), np64(rssm.hid_shared.weight)
    h = x @ w_shared.T + np64(rssm.hid_block.bias)
    h += np.concatenate([d[:, i * k : (i + 1) * k] @ w_block[i] for i in range(g)], -1)
    h = silu(rms_norm(h, np64(rssm.hid_norm.weight), eps))
    w_gru, b_gru = np64(rssm.gru.weight), np64(rssm.gru.bias).reshape(g, 3 * k)
    new = []
    for i in range(g):
        gates = h[:, i * k : (i + 1) * k] @ w_gru[i] + b_gru[i]
        r, c, u = gates[:, :k], gates[:, k : 2 * k], gates[:, 2 * k :]
        reset, update = sigmoid(r), sigmoid(u - 1.0)
        new.append(update * np.tanh(reset * c) + (1 - update) * d[:, i * k : (i + 1) * k])
    np.testing.assert_allclose(np64(got), np.concatenate(new, -1), rtol=1e-4, atol=1e-5)


# ----- the world model loss -------------------------------------------------------------------


def test_world_model_loss_terms_and_scales(space, helpers):
    """L = rec + rew + con + 1.0 dyn + 0.1 rep (eq. 5); dyn = KL(sg(post) || prior) trains the
    prior alone, with scale 1.0; the continue target is (1 - terminal) * gamma (contdisc)."""
    agent = agent_for(space, helpers, rssm__free_nats=0.0)  # free bits off: the KL itself
    wm = agent.wm
    batch = agent._to_device(helpers.random_batch(space, 2, 8))
    torch.manual_seed(7)
    _, _, post, prior = wm.observe(batch)
    torch.manual_seed(7)
    total, metrics, (deter, stoch, feat) = wm.loss(batch)

    p, q = np64(post), np64(prior)
    kl = (p * (np.log(p) - np.log(q))).sum((-2, -1))  # summed over the latent variables
    assert metrics["loss/dyn"].item() == pytest.approx(kl.mean(), rel=1e-5)
    assert metrics["loss/rep"].item() == pytest.approx(kl.mean(), rel=1e-5)
    gamma = 1.0 - 1.0 / agent.cfg.horizon
    target = (1.0 - np64(batch["is_terminal"])) * gamma
    assert target.min() == 0.0 and target.max() == pytest.approx(332 / 333)
    x = np64(wm.cont(feat).squeeze(-1))
    bce = -(target * np.log(sigmoid(x)) + (1 - target) * np.log(1 - sigmoid(x)))
    assert metrics["loss/continue"].item() == pytest.approx(bce.mean(), rel=1e-5)
    rest = sum(metrics[k].item() for k in ("loss/decoder", "loss/reward", "loss/continue"))
    assert total.item() == pytest.approx(rest + 1.0 * kl.mean() + 0.1 * kl.mean(), rel=1e-5)
    # The prior's parameters see dyn alone, at scale 1.0, and the posterior under sg.
    params = list(wm.rssm.prior_logit.parameters())
    got = torch.autograd.grad(total, params, retain_graph=True)
    dyn = (post.detach() * (post.detach().log() - prior.log())).sum((-2, -1)).mean()
    want = torch.autograd.grad(1.0 * dyn, params)
    for a, b in zip(got, want, strict=True):
        torch.testing.assert_close(a, b, rtol=1e-4, atol=1e-7)


def test_free_bits_clip_both_kl_terms(space, helpers):
    agent = agent_for(space, helpers, rssm__free_nats=1e3)  # far above any KL here
    _, metrics, _ = agent.wm.loss(agent._to_device(helpers.random_batch(space, 2, 8)))
    assert metrics["loss/dyn"].item() == metrics["loss/rep"].item() == 1e3


def test_reward_and_critic_heads_start_at_exactly_zero(space, helpers):
    agent = agent_for(space, helpers)
    feat = torch.randn(7, agent.wm.rssm.feat_dim) * 5
    with torch.no_grad():
        assert torch.equal(agent.wm.reward_mean(feat), torch.zeros(7))
        assert torch.equal(agent.wm.twohot.mean(agent.ac.critic(feat)), torch.zeros(7))
        assert torch.equal(agent.wm.twohot.mean(agent.ac.critic.slow(feat)), torch.zeros(7))
        assert not torch.equal(agent.wm.cont(feat), torch.zeros(7, 1))  # outscale 1


# ----- the actor-critic loss ------------------------------------------------------------------


class FixedImagination(nn.Module):
    """A stand-in world model whose imagination is a fixed set of states: reward and continue
    are fixed linear read-outs, so the losses are functions of known numbers."""

    def __init__(self, feats: torch.Tensor, twohot: TwoHot, seed: int = 0):
        super().__init__()
        gen = torch.Generator().manual_seed(seed)
        self.feats, self.twohot, self.rssm = feats, twohot, self
        self.w_rew = torch.randn(feats.shape[-1], generator=gen)
        self.w_con = torch.randn(feats.shape[-1], generator=gen) * 0.2
        self.actions = None

    def imagine(self, deter, stoch, policy, horizon, grad=False):
        self.actions = torch.stack([policy(self.feats[t]) for t in range(horizon)])
        return self.feats, self.actions

    def reward_mean(self, feat):
        return feat @ self.w_rew

    def continue_prob(self, feat):
        return torch.sigmoid(2.0 + feat @ self.w_con)


def expected_actor_critic(ac, wm, feats, actent, slowreg, lam, stats0, backprop):
    """(policy loss, value loss) by the formulas of sec. 3.2, in float64."""
    twohot = wm.twohot
    with torch.no_grad():
        mean, std = (np64(t) for t in ac.actor.dist(feats[:-1]))
        logits = np64(ac.critic(feats))
        v = np64(twohot.mean(ac.critic(feats)))
        slow = np64(twohot.mean(ac.critic.slow(feats[:-1])))
        rew, con = np64(wm.reward_mean(feats[1:])), np64(wm.continue_prob(feats))
    a = np64(wm.actions)
    H = a.shape[0]
    # R_t = r_{t+1} + c_{t+1} [(1 - lam) v_{t+1} + lam R_{t+1}], R_H = v_H (disc in c, contdisc)
    R = np.zeros((H + 1, v.shape[1]))
    R[H] = v[H]
    for t in reversed(range(H)):
        R[t] = rew[t] + con[t + 1] * ((1 - lam) * v[t + 1] + lam * R[t + 1])
    R = R[:H]
    lo, hi = np.quantile(R, [0.05, 0.95])
    lo, hi = stats0[0] + 0.01 * (lo - stats0[0]), stats0[1] + 0.01 * (hi - stats0[1])
    scale = max(1.0, hi - lo)
    w = np.cumprod(con, 0)[:H]  # probability that the imagined episode is still alive
    adv = (R - v[:H]) / scale
    ent = (np.log(std) + 0.5 * np.log(2 * np.pi * np.e)).sum(-1)
    if backprop:  # the value of the differentiable return, maximised
        policy = np.mean(w * -(adv + actent * ent))
    else:
        logp = (-0.5 * ((a - mean) / std) ** 2 - np.log(std) - 0.5 * np.log(2 * np.pi)).sum(-1)
        policy = np.mean(w * -(logp * adv + actent * ent))
    bins = symexp_bins(255, 20.0)
    value = np.mean(
        w * (twohot_ce(logits[:H], R, bins) + slowreg * twohot_ce(logits[:H], slow, bins))
    )
    return policy, value


@pytest.mark.parametrize("actor_grad", ["reinforce", "backprop"])
def test_actor_and_critic_losses(space, helpers, actor_grad):
    H, B, T = 5, 2, 4
    agent = agent_for(
        space,
        helpers,
        actor_grad=actor_grad,
        imag_length=H,
        imag_last=0,
        repval_loss=False,
        actent=0.05,  # large enough that the entropy term's sign shows
    )
    ac = agent.ac
    gen = torch.Generator().manual_seed(1)
    with torch.no_grad():  # critics with slopes, and a slow copy that differs from the fast one
        for p in ac.critic.net.parameters():
            p.add_(torch.randn(p.shape, generator=gen) * 0.1)
        for p in ac.critic.slow.parameters():
            p.add_(torch.randn(p.shape, generator=gen) * 0.1)
        ac.retnorm.stats.copy_(torch.tensor([-3.0, 5.0]))
    feats = torch.randn(H + 1, B * T, agent.wm.rssm.feat_dim, generator=gen)
    wm = FixedImagination(feats, agent.wm.twohot)
    deter = torch.zeros(B, T, agent.wm.rssm.deter)
    stoch = torch.zeros(B, T, agent.wm.rssm.stoch, agent.wm.rssm.classes)
    total, metrics, _ = ac.loss(wm, deter, stoch, None, None)
    cfg = agent.cfg
    policy, value = expected_actor_critic(
        ac, wm, feats, cfg.actent, cfg.slowreg, cfg.lam, (-3.0, 5.0), actor_grad == "backprop"
    )
    assert metrics["loss/actor"].item() == pytest.approx(policy, rel=1e-4, abs=1e-6)
    assert metrics["loss/critic"].item() == pytest.approx(value, rel=1e-4)
    assert total.item() == pytest.approx(policy + value, rel=1e-4)


def test_replayed_value_loss(space, helpers):
    """Critic regression on lambda-returns of the replayed steps that bootstrap from each
    state's imagined return; an episode's last step (before is_first) has no weight and cuts
    the recursion; a terminal step has no value after it (reference repl_loss)."""
    agent = agent_for(space, helpers)
    ac, twohot = agent.ac, agent.wm.twohot
    gen = torch.Generator().manual_seed(2)
    with torch.no_grad():
        for p in ac.critic.net.parameters():
            p.add_(torch.randn(p.shape, generator=gen) * 0.1)
    B, T = 2, 6
    feat = torch.randn(B, T, agent.wm.rssm.feat_dim, generator=gen)
    boot = torch.randn(B, T, generator=gen) * 3
    is_first = torch.zeros(B, T, dtype=torch.bool)
    is_first[0, 4] = True  # step 3 of sequence 0 is an episode's last
    is_terminal = torch.zeros(B, T, dtype=torch.bool)
    is_terminal[1, 2] = True
    batch = {"is_first": is_first, "is_terminal": is_terminal, "reward": torch.randn(B, T)}
    got = ac.replay_value_loss(twohot, feat, boot, batch, T)

    cfg, gamma = agent.cfg, 1.0 - 1.0 / agent.cfg.horizon
    lam, r, b = cfg.lam, np64(batch["reward"]), np64(boot)
    last = np.zeros((B, T))
    last[:, :-1] = np64(is_first)[:, 1:]
    term = np64(is_terminal)
    R = np.zeros((B, T))
    R[:, -1] = b[:, -1]
    for t in reversed(range(T - 1)):
        c = lam * (1 - last[:, t + 1])
        R[:, t] = r[:, t + 1] + gamma * (1 - term[:, t + 1]) * (
            (1 - c) * b[:, t + 1] + c * R[:, t + 1]
        )
    with torch.no_grad():
        logits = np64(ac.critic(feat))[:, :-1]
        slow = np64(twohot.mean(ac.critic.slow(feat)))[:, :-1]
    bins = symexp_bins(255, 20.0)
    loss = twohot_ce(logits, R[:, :-1], bins) + cfg.slowreg * twohot_ce(logits, slow, bins)
    weight = 1 - last[:, :-1]
    assert weight[0, 3] == 0 and weight.sum() == B * (T - 1) - 1
    assert got.item() == pytest.approx(np.mean(weight * loss), rel=1e-4)


def test_slow_critic_follows_the_critic_by_its_rate_every_update(space, helpers):
    agent = agent_for(space, helpers, slow_critic__every=2, opt__warmup=0)
    critic = agent.ac.critic
    rate = agent.cfg.slow_critic.rate
    with torch.no_grad():
        for p in critic.slow.parameters():
            p.normal_()
    batch = helpers.random_batch(space, 2, 8)
    for update in range(3):
        slow = [np64(p) for p in critic.slow.parameters()]
        agent.train_step(batch)
        # After the optimiser step, as the reference (slowval.update() follows opt): the
        # critic's new weights.
        fast = [np64(p) for p in critic.net.parameters()]
        now = [np64(p) for p in critic.slow.parameters()]
        for s, f, n in zip(slow, fast, now, strict=True):
            if update % 2 == 0:  # slow <- slow + rate (fast - slow)
                np.testing.assert_allclose(n, s + rate * (f - s), rtol=1e-5, atol=1e-7)
            else:
                np.testing.assert_array_equal(n, s)
