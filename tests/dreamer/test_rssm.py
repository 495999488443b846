import torch

from f1exp.dreamer import build_agent
from f1exp.dreamer.nets import BlockLinear


def make_wm(space, helpers):
    torch.manual_seed(0)
    return build_agent(helpers.make_cfg(), space, helpers.act_space).wm


def test_observe_and_imagine_shapes(space, helpers):
    wm = make_wm(space, helpers)
    B, T, H = 3, 10, 5
    tiny = helpers.tiny_model
    D, S, C = tiny["deter"], tiny["stoch"], tiny["classes"]
    deter, stoch, post, prior = wm.observe(helpers.random_batch(space, B, T))
    assert deter.shape == (B, T, D) and stoch.shape == (B, T, S, C)
    assert post.shape == prior.shape == (B, T, S, C)
    assert torch.allclose(post.sum(-1), torch.ones(B, T, S))
    assert torch.equal(stoch.detach().sum(-1), torch.ones(B, T, S))  # one-hot
    feat, actions = wm.rssm.imagine(
        deter[:, -1], stoch[:, -1], lambda f: torch.zeros(f.shape[0], 2), H
    )
    assert feat.shape == (H + 1, B, D + S * C) and actions.shape == (H, B, 2)  # time-major
    assert torch.equal(feat[0], wm.rssm.feat(deter[:, -1], stoch[:, -1]))


def test_imagination_steps_the_prior_with_the_policys_actions(space, helpers):
    """One imagined step: the GRU core on the start state and the policy's action, then a
    latent drawn from the prior at the new state (never the posterior, which needs an
    observation): over many draws the class frequencies are the prior's probabilities."""
    wm = make_wm(space, helpers)
    rssm, N = wm.rssm, 20000
    with torch.no_grad():
        deter, stoch, _, _ = wm.observe(helpers.random_batch(space, 1, 8))
    start = deter[:, -1].expand(N, -1).clone(), stoch[:, -1].expand(N, -1, -1).clone()
    action = torch.tensor([[0.5, -0.3]])
    seen = []

    def policy(feat):
        seen.append(feat)
        return action.expand(N, 2)

    with torch.no_grad():
        feats, actions = rssm.imagine(*start, policy, 1)
        expected = rssm.core(start[0][:1], start[1][:1], rssm.embed_action(action))
        prior = rssm.prior_probs(expected)[0]
    torch.testing.assert_close(seen[0], rssm.feat(*start))  # the policy saw the start state
    assert torch.equal(actions[0], action.expand(N, 2))
    D = rssm.deter
    torch.testing.assert_close(feats[1, :, :D], expected.expand(N, -1))
    onehot = feats[1, :, D:].view(N, rssm.stoch, rssm.classes)
    assert torch.equal(onehot.sum(-1), torch.ones(N, rssm.stoch))
    # 20000 draws: the standard error of a frequency is at most 0.0035.
    assert (onehot.mean(0) - prior).abs().max() < 0.02


def test_is_first_resets_the_state_mid_sequence(space, helpers):
    wm = make_wm(space, helpers)
    batch = helpers.random_batch(space, 2, 12)
    k = 5
    batch["is_first"][:] = False
    batch["is_first"][:, k] = True
    tokens = wm.encode(batch)
    prev = torch.cat([torch.zeros(2, 1, 2), batch["action"][:, :-1]], 1)
    with torch.no_grad():
        full = wm.rssm.observe(tokens, prev, batch["is_first"], sample=False)[0]
        tail = wm.rssm.observe(tokens[:, k:], prev[:, k:], batch["is_first"][:, k:], sample=False)[
            0
        ]
    assert torch.allclose(full[:, k:], tail, atol=1e-6)
    assert not torch.allclose(full[:, k - 1], full[:, k])


def test_block_linear_keeps_blocks_independent():
    torch.manual_seed(0)
    layer = BlockLinear(16, 24, blocks=4)
    x = torch.randn(3, 16)
    y = layer(x)
    x2 = x.clone()
    x2[:, 4:8] += 1.0  # block 1 of the input (4 inputs per block)
    y2 = layer(x2)
    changed = (y2 - y).abs().sum(0) > 0
    assert changed.tolist() == [i // 6 == 1 for i in range(24)]  # only block 1 of the output
    # Each block is an ordinary linear map of its slice.
    assert torch.allclose(y[:, 6:12], x[:, 4:8] @ layer.weight[1] + layer.bias[6:12], atol=1e-6)


def test_cast_once_filter_step_equals_the_autocast_one(space, helpers):
    """Under bfloat16 autocast observe runs the step on weights cast once per sequence
    (filter_step_with); autocast casting them at every matmul gives the same numbers."""
    rssm = build_agent(helpers.make_cfg(), space, helpers.act_space).wm.rssm
    B, bf16 = 5, torch.bfloat16
    gen = torch.Generator().manual_seed(3)
    stoch = torch.nn.functional.one_hot(
        torch.randint(rssm.classes, (B, rssm.stoch), generator=gen), rssm.classes
    )
    inputs = (
        torch.randn(B, rssm.deter, generator=gen).to(bf16),
        stoch.to(bf16),
        torch.randn(B, rssm.hidden, generator=gen).to(bf16),
        torch.randn(B, rssm.hidden, generator=gen).to(bf16),
        torch.rand(B, rssm.stoch, generator=gen),
    )
    with torch.no_grad(), torch.autocast("cpu", dtype=bf16):
        want = rssm.filter_step(*inputs)
        low = {n: p.to(bf16) for n, p in rssm.named_parameters()}
        got = rssm.filter_step_with(low, *inputs)
    assert [x.dtype for x in got] == [bf16, bf16, torch.float32]  # probs in float32
    for g, w in zip(got, want, strict=True):
        assert torch.equal(g, w)
