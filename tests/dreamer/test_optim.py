import pytest
import torch

from f1exp.dreamer.optim import LaProp


def make(params, **kw):
    cfg = dict(
        lr=0.1,
        eps=1e-20,
        beta1=0.9,
        beta2=0.999,
        warmup=0,
        clip="none",
        agc=0.3,
        agc_pmin=1e-3,
        max_norm=100.0,
    )
    cfg.update(kw)
    return LaProp({"all": params}, **cfg)


def test_two_laprop_steps_by_hand():
    p = torch.nn.Parameter(torch.tensor([1.0, -2.0]))
    opt = make([p])
    g1, g2 = torch.tensor([0.5, -4.0]), torch.tensor([1.0, 2.0])
    p.grad = g1.clone()
    assert opt.step()[0]
    # Step 1: nu = 0.001 g^2, debiased = g^2, u = sign(g); mu = 0.1 u, debiased = u.
    expected = torch.tensor([1.0, -2.0]) - 0.1 * torch.sign(g1)
    assert torch.allclose(p.data, expected)
    p.grad = g2.clone()
    opt.step()
    nu = 0.999 * 0.001 * g1**2 + 0.001 * g2**2
    u2 = g2 / (nu / (1 - 0.999**2)).sqrt()
    mu = 0.9 * (0.1 * torch.sign(g1)) + 0.1 * u2
    expected = expected - 0.1 * mu / (1 - 0.9**2)
    assert torch.allclose(p.data, expected, atol=1e-6)


def test_warmup_starts_at_zero_and_ramps_linearly():
    p = torch.nn.Parameter(torch.zeros(3))
    opt = make([p], warmup=4)
    lrs = []
    for _ in range(6):
        lrs.append(opt.current_lr())
        p.grad = torch.ones(3)
        opt.step()
    assert lrs == pytest.approx([0.0, 0.025, 0.05, 0.075, 0.1, 0.1])


def test_agc_clips_each_parameter_to_a_fraction_of_its_norm():
    big = torch.nn.Parameter(torch.full((4,), 2.0))  # |p| = 4
    small = torch.nn.Parameter(torch.zeros(2))  # |p| = 0 -> pmin
    opt = make([big, small], clip="agc", agc=0.3, agc_pmin=1e-3)
    big.grad = torch.full((4,), 10.0)  # |g| = 20 > 0.3 x 4
    small.grad = torch.tensor([3e-4, 0.0])  # |g| = 3e-4 == 0.3 x 1e-3: not clipped
    ok, metrics = opt.step()
    assert ok
    assert big.grad.norm().item() == pytest.approx(0.3 * 4.0)
    assert small.grad.tolist() == pytest.approx([3e-4, 0.0])
    assert metrics["clip_fraction"].item() == pytest.approx(0.5)


def test_global_norm_clipping():
    a, b = torch.nn.Parameter(torch.zeros(1)), torch.nn.Parameter(torch.zeros(1))
    opt = make([a, b], clip="global_norm", max_norm=1.0)
    a.grad, b.grad = torch.tensor([3.0]), torch.tensor([4.0])
    opt.step()
    assert [a.grad.item(), b.grad.item()] == pytest.approx([0.6, 0.8])


def test_non_finite_gradient_changes_nothing():
    p = torch.nn.Parameter(torch.tensor([1.0, 2.0]))
    opt = make([p])
    p.grad = torch.tensor([1.0, 1.0])
    opt.step()
    before = (p.data.clone(), opt.nu[0].clone(), opt.mu[0].clone(), opt.count)
    p.grad = torch.tensor([float("inf"), 1.0])
    ok, metrics = opt.step()
    assert not ok and not torch.isfinite(metrics["grad_norm"])
    assert torch.equal(p.data, before[0]) and torch.equal(opt.nu[0], before[1])
    assert torch.equal(opt.mu[0], before[2]) and opt.count == before[3]


def test_bad_clip_mode_names_the_key():
    with pytest.raises(ValueError, match="agent.opt.clip"):
        make([torch.nn.Parameter(torch.zeros(1))], clip="sometimes")
