import math

import pytest
import torch

from f1exp.dreamer.distributions import (
    bounded_normal,
    categorical_kl,
    normal_entropy,
    normal_logp,
    sample_onehot,
    softmax,
    unimix_probs,
)
from f1exp.dreamer.world_model import kl_losses


def test_unimix_probabilities():
    logits = torch.tensor([[100.0, 0.0, 0.0, 0.0]])
    probs = unimix_probs(logits, 0.01)
    # (1 - 0.01) x softmax + 0.01 / 4: the argmax gets 0.99 + 0.0025, the others 0.0025.
    assert probs[0].tolist() == pytest.approx([0.9925, 0.0025, 0.0025, 0.0025], abs=1e-6)
    assert torch.allclose(
        softmax(torch.tensor([1.0, 2.0, 3.0])), torch.softmax(torch.tensor([1.0, 2.0, 3.0]), -1)
    )


def test_onehot_sample_follows_inverse_cdf_and_passes_straight_through():
    probs = torch.tensor([[0.2, 0.5, 0.3]], requires_grad=True)
    # cdf = 0.2, 0.7, 1.0: u = 0.1 -> class 0, 0.5 -> class 1, 0.95 -> class 2.
    for u, cls in ((0.1, 0), (0.5, 1), (0.95, 2)):
        s = sample_onehot(probs, torch.tensor([u]))
        assert s.detach()[0].tolist() == [1.0 if i == cls else 0.0 for i in range(3)]
    weights = torch.tensor([[1.0, 2.0, 3.0]])
    (sample_onehot(probs, torch.tensor([0.5])) * weights).sum().backward()
    assert probs.grad.tolist() == [[1.0, 2.0, 3.0]]  # d(sample)/d(probs) = identity


def test_onehot_sample_frequencies():
    torch.manual_seed(0)
    probs = torch.tensor([0.1, 0.6, 0.3]).expand(20000, 1, 3)
    freq = sample_onehot(probs).mean((0, 1))
    assert torch.allclose(freq, torch.tensor([0.1, 0.6, 0.3]), atol=0.015)


def test_free_bits_below_one_nat_give_exactly_one_and_no_gradient():
    logits = torch.randn(5, 32, 4)
    post_logits = (logits + 0.01 * torch.randn_like(logits)).requires_grad_()
    prior_logits = logits.clone().requires_grad_()
    post, prior = unimix_probs(post_logits, 0.01), unimix_probs(prior_logits, 0.01)
    dyn, rep, kl = kl_losses(post, prior, 1.0)
    assert (kl < 1.0).all()
    assert dyn.tolist() == [1.0] * 5 and rep.tolist() == [1.0] * 5
    (dyn.sum() + rep.sum()).backward()
    assert post_logits.grad.abs().max().item() == 0.0
    assert prior_logits.grad.abs().max().item() == 0.0


def test_kl_above_free_bits_trains_prior_by_dyn_and_posterior_by_rep():
    post_logits = torch.randn(3, 32, 4).mul(3).requires_grad_()
    prior_logits = torch.randn(3, 32, 4).requires_grad_()
    post, prior = unimix_probs(post_logits, 0.01), unimix_probs(prior_logits, 0.01)
    dyn, rep, kl = kl_losses(post, prior, 1.0)
    p, q = post.detach(), prior.detach()
    expected = (p * (p.log() - q.log())).sum((-2, -1))
    assert (expected > 1.0).all()
    assert torch.allclose(kl, expected) and torch.allclose(dyn, expected)
    assert torch.allclose(categorical_kl(p, q), expected)
    dyn.sum().backward(retain_graph=True)
    assert post_logits.grad is None and prior_logits.grad.abs().sum() > 0
    prior_logits.grad = None
    rep.sum().backward()
    assert prior_logits.grad is None and post_logits.grad.abs().sum() > 0


def test_bounded_normal_std_range_and_mean():
    raw = torch.tensor([[0.0, -1e4, 0.0, 1e4], [2.0, 0.0, 0.0, 0.0]])
    mean, std = bounded_normal(raw, 0.1, 1.0)
    assert mean[0].tolist() == [0.0, -1.0] and mean[1, 0].item() == pytest.approx(math.tanh(2))
    # std = 0.9 sigmoid(x + 2) + 0.1: 0.1 at -inf, 1.0 at +inf, 0.9 sigmoid(2) + 0.1 at 0.
    assert std[0, 0].item() == pytest.approx(0.9 / (1 + math.exp(-2)) + 0.1)
    assert std[0, 1].item() == pytest.approx(1.0)
    mean, std = bounded_normal(torch.tensor([[0.0, -1e4]]), 0.1, 1.0)
    assert std[0, 0].item() == pytest.approx(0.1)


def test_normal_logp_and_entropy_match_torch_distributions():
    mean, std = torch.randn(7, 2), torch.rand(7, 2) + 0.1
    x = torch.randn(7, 2)
    ref = torch.distributions.Normal(mean, std)
    assert torch.allclose(normal_logp(x, mean, std), ref.log_prob(x).sum(-1), atol=1e-5)
    assert torch.allclose(normal_entropy(std), ref.entropy().sum(-1), atol=1e-5)
