import math

import pytest
import torch

from f1exp.dreamer.transforms import TwoHot, symexp, symlog


def test_symlog_symexp_are_inverse_and_match_the_closed_form():
    x = torch.tensor([-1e6, -100.0, -1.0, -1e-3, 0.0, 1e-3, 1.0, 100.0, 1e6], dtype=torch.float64)
    assert torch.allclose(symexp(symlog(x)), x, rtol=1e-12, atol=0)
    # symlog(e - 1) = ln(e) = 1 and symlog is odd.
    assert symlog(torch.tensor(math.e - 1, dtype=torch.float64)).item() == pytest.approx(1.0)
    assert symlog(torch.tensor(-(math.e - 1), dtype=torch.float64)).item() == pytest.approx(-1.0)


def test_bins_are_symexp_spaced_symmetric_with_exact_zero():
    th = TwoHot(255, 20.0)
    expected = symexp(torch.linspace(-20, 20, 255, dtype=torch.float64)).float()
    assert th.bins.shape == (255,)
    assert torch.allclose(th.bins, expected, rtol=1e-6)
    assert th.bins[127].item() == 0.0
    assert torch.equal(th.bins, -th.bins.flip(0))


def twohot_vector(th: TwoHot, target: torch.Tensor) -> torch.Tensor:
    """The twohot vector of each target, from the encoding the loss uses."""
    below, above, w = th.encode(target)
    probs = torch.zeros(*target.shape, th.bins.numel())
    probs.scatter_add_(-1, below.unsqueeze(-1), w.unsqueeze(-1))
    probs.scatter_add_(-1, above.unsqueeze(-1), (1 - w).unsqueeze(-1))
    return probs


def test_twohot_weights_between_two_bins_by_hand():
    # 5 bins: symexp(-2, -1, 0, 1, 2) = -(e^2 - 1), -(e - 1), 0, e - 1, e^2 - 1.
    th = TwoHot(5, 2.0)
    e1 = math.e - 1
    assert th.bins[3].item() == pytest.approx(e1, rel=1e-6)
    probs = twohot_vector(th, torch.tensor([1.0]))[0]
    # 1.0 lies between bins 0 and e - 1: weight on 0 is (e - 1 - 1) / (e - 1).
    w_below = (e1 - 1.0) / e1
    assert probs.tolist() == pytest.approx([0.0, 0.0, w_below, 1 - w_below, 0.0], abs=1e-6)
    # The expectation of that twohot vector is the target again: (1 - w) (e - 1) = 1.
    logits = torch.log(probs.clamp_min(1e-30))
    assert th.mean(logits).item() == pytest.approx(1.0, abs=1e-5)
    # Cross-entropy against uniform logits is ln(5) whatever the target.
    assert th.loss(torch.zeros(5), torch.tensor(1.0)).item() == pytest.approx(math.log(5))


def test_twohot_round_trip_and_outer_bins():
    th = TwoHot(255, 20.0)
    targets = torch.tensor([-12345.6, -3.3, -0.01, 0.0, 0.5, 7.0, 250.0, 1e5])
    probs = twohot_vector(th, targets)
    assert torch.allclose(probs.sum(-1), torch.ones(len(targets)))
    assert torch.allclose(probs @ th.bins, targets, rtol=1e-5, atol=1e-5)
    # At most two neighbouring bins carry weight.
    nz = [torch.nonzero(p).flatten().tolist() for p in probs]
    assert all(len(i) <= 2 and (len(i) < 2 or i[1] - i[0] == 1) for i in nz)
    beyond = twohot_vector(th, torch.tensor([1e12, -1e12]))
    assert beyond[0, -1].item() == 1.0 and beyond[1, 0].item() == 1.0


def test_uniform_logits_predict_exactly_zero():
    # Zero-initialised reward / value heads must start at exactly 0.
    th = TwoHot(255, 20.0)
    assert th.mean(torch.zeros(3, 255)).tolist() == [0.0, 0.0, 0.0]


def test_twohot_loss_gradient_matches_softmax_minus_target():
    th = TwoHot(255, 20.0)
    logits = torch.randn(4, 255, requires_grad=True)
    target = torch.tensor([0.3, -2.0, 40.0, 0.0])
    th.loss(logits, target).sum().backward()
    expected = torch.softmax(logits.detach(), -1) - twohot_vector(th, target)
    assert torch.allclose(logits.grad, expected, atol=1e-6)
