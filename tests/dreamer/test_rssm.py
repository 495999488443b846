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


def test_imagination_never_reads_observations(space, helpers):
    wm = make_wm(space, helpers)
    batch = helpers.random_batch(space, 2, 8)
    with torch.no_grad():
        deter, stoch, _, _ = wm.observe(batch)
    start = (deter[:, -1].clone(), stoch[:, -1].clone())
    actions = torch.rand(6, 2, 2) * 2 - 1
    calls = iter(range(6))

    def policy(feat):
        return actions[next(calls)]

    def rollout():
        torch.manual_seed(1)
        return wm.rssm.imagine(*start, policy, 6)[0]

    first = rollout()
    # Poison everything that belongs to observing: the batch, the encoder and the posterior.
    for value in batch.values():
        if value.dtype.is_floating_point:
            value.fill_(float("nan"))
    with torch.no_grad():
        for module in (wm.encoder, wm.rssm.post_deter, wm.rssm.post_tokens, wm.rssm.post_logit):
            for p in module.parameters():
                p.fill_(float("nan"))
    calls = iter(range(6))
    second = rollout()
    assert torch.isfinite(second).all()
    assert torch.equal(first, second)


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
