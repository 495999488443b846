"""The filter's weight gradient in one batched pass (f1exp/dreamer/loop_grad.py) against plain
autograd through the loop: the same sum, so the same gradients up to float rounding."""

import pytest
import torch
from torch import nn

from f1exp.dreamer import build_agent
from f1exp.dreamer.loop_grad import LoopWeightGrad


class Elman(nn.Module):
    """h_t = tanh(W h_{t-1} + U x_t), y_t = V h_t: a recurrence whose weights every step uses."""

    def __init__(self, hidden: int = 5, inp: int = 3):
        super().__init__()
        self.W = nn.Linear(hidden, hidden)
        self.U = nn.Linear(inp, hidden, bias=False)
        self.V = nn.Linear(hidden, 2)

    def step(self, h, x):
        h = torch.tanh(self.W(h) + self.U(x))
        return h, self.V(h)


def elman_loss(net: Elman, xs: torch.Tensor, batched: bool) -> torch.Tensor:
    h = torch.zeros(xs.shape[1], net.W.in_features, dtype=xs.dtype)
    lwg = LoopWeightGrad(net.step, list(net.parameters())) if batched else None
    if lwg is not None:
        h = lwg.start(h)
    loss = 0.0
    for t in range(xs.shape[0]):
        if lwg is None:
            h, y = net.step(h, xs[t])
        else:
            lwg.record(t, (h, xs[t]))
            with lwg.frozen():
                outputs = net.step(h, xs[t])
            h, y = lwg.tap(t, outputs)
        loss = loss + (y**2).sum() * (t + 1)
    return loss


def test_batched_weight_gradient_of_a_recurrence_equals_autograd_through_the_loop():
    torch.manual_seed(0)
    net = Elman().double()
    xs = torch.randn(7, 4, 3, dtype=torch.float64, requires_grad=True)
    grads = {}
    for batched in (False, True):
        net.zero_grad()
        xs.grad = None
        loss = elman_loss(net, xs, batched)
        loss.backward()
        grads[batched] = [p.grad.clone() for p in net.parameters()] + [xs.grad.clone()]
        assert all(p.requires_grad for p in net.parameters())  # unfrozen after the loop
    for plain, batched in zip(grads[False], grads[True], strict=True):
        torch.testing.assert_close(batched, plain, rtol=1e-12, atol=1e-12)


def test_a_second_backward_adds_the_same_gradient_again():
    torch.manual_seed(1)
    net = Elman().double()
    xs = torch.randn(4, 2, 3, dtype=torch.float64)
    loss = elman_loss(net, xs, batched=True)
    loss.backward(retain_graph=True)
    once = [p.grad.clone() for p in net.parameters()]
    loss.backward()
    for p, g in zip(net.parameters(), once, strict=True):
        torch.testing.assert_close(p.grad, 2 * g, rtol=1e-12, atol=1e-12)


def test_frozen_weights_require_grad_again_after_an_exception():
    net = Elman()
    lwg = LoopWeightGrad(net.step, list(net.parameters()))
    with pytest.raises(RuntimeError, match="inside"):
        with lwg.frozen():
            assert not any(p.requires_grad for p in net.parameters())
            raise RuntimeError("inside")
    assert all(p.requires_grad for p in net.parameters())


# (compute dtype, tolerance of each gradient's relative error): in bfloat16 the loop sums 12
# bfloat16 products per weight, the batched pass one product accumulated in float32.
DTYPES = {"float32": 1e-4, "bfloat16": 3e-2}


@pytest.mark.parametrize("dtype", DTYPES)
def test_world_model_gradients_match_with_and_without_the_batched_pass(space, helpers, dtype):
    """Every world-model parameter's gradient (and the loss) on a batch with a reset in the
    middle of a sequence (random_batch): batched_weight_grad on == off, in float32 and with the
    world model under bfloat16 autocast (agent.compute_world_model)."""
    cfg = helpers.make_cfg(compute_dtype=dtype, compute_world_model="true")
    agent = build_agent(cfg, space, helpers.act_space)
    batch = agent._to_device(helpers.random_batch(space, 3, 12))
    results = {}
    for batched in (False, True):
        agent.wm.rssm.batched_weight_grad = batched
        torch.manual_seed(5)
        with agent.autocast():
            total, _, (deter, _, _) = agent.wm.loss(batch)
        assert deter.dtype == getattr(torch, dtype)
        agent.opt.zero_grad()
        total.backward()
        grads = {n: p.grad.clone() for n, p in agent.wm.named_parameters() if p.grad is not None}
        results[batched] = (total.item(), grads)
    (loss_plain, plain), (loss_batched, batched) = results[False], results[True]
    assert loss_batched == pytest.approx(loss_plain, rel=1e-6)  # the same forward
    assert plain.keys() == batched.keys()
    loop_params = {n for n in plain if n.startswith("rssm.") and "prior" not in n}
    assert {"rssm.gru.weight", "rssm.hid_shared.weight", "rssm.post_logit.weight"} <= loop_params
    for name, grad in plain.items():
        err = (batched[name] - grad).norm() / grad.norm().clamp_min(1e-12)
        assert err <= DTYPES[dtype], (name, err.item())


def test_no_batched_pass_without_gradients(space, helpers):
    agent = build_agent(helpers.make_cfg(), space, helpers.act_space)
    assert agent.wm.rssm.batched_weight_grad  # the default
    with torch.no_grad():
        assert agent.wm.rssm._loop_weight_grad() is None
    assert agent.wm.rssm._loop_weight_grad() is not None
