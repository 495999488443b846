"""RMSNorm against its closed form, in both paths: training (autograd Function with a
hand-written backward) and acting (inference mode on one observation)."""

import torch

from f1exp.dreamer.nets import RMSNorm

EPS = 1e-4


def closed_form(x, w):
    return x / torch.sqrt((x * x).mean(-1, keepdim=True) + EPS) * w


def test_rmsnorm_forward_and_backward_match_the_closed_form():
    torch.manual_seed(0)
    norm = RMSNorm(16, eps=EPS)
    with torch.no_grad():
        norm.weight.uniform_(0.5, 1.5)
    x = torch.randn(4, 16, dtype=torch.float64, requires_grad=True)
    norm = norm.double()
    y = norm(x)
    torch.testing.assert_close(y, closed_form(x, norm.weight))
    grad = torch.randn_like(y)
    gx, gw = torch.autograd.grad(y, (x, norm.weight), grad)
    x2 = x.detach().clone().requires_grad_(True)
    w2 = norm.weight.detach().clone().requires_grad_(True)
    want_gx, want_gw = torch.autograd.grad(closed_form(x2, w2), (x2, w2), grad)
    torch.testing.assert_close(gx, want_gx)
    torch.testing.assert_close(gw, want_gw)


def test_rmsnorm_when_acting_matches_the_closed_form():
    torch.manual_seed(1)
    norm = RMSNorm(256, eps=EPS)
    with torch.no_grad():
        norm.weight.uniform_(0.5, 1.5)
    x = torch.randn(1, 256)
    with torch.inference_mode():
        got = norm(x)
    torch.testing.assert_close(got, closed_form(x, norm.weight.detach()), rtol=1e-5, atol=1e-6)
