"""No host syncs inside the update's loops: on a GPU every read of a tensor's value by Python
(`.item()`, `bool(t)`, `float(t)`) waits for the device to finish everything queued. All of them
go through aten._local_scalar_dense, which a dispatch mode sees on CPU too."""

import torch
from torch.utils._python_dispatch import TorchDispatchMode

from f1exp.dreamer import build_agent


class ScalarReads(TorchDispatchMode):
    """Counts the tensor-to-Python scalar reads made inside the block."""

    def __init__(self):
        super().__init__()
        self.count = 0

    def __torch_dispatch__(self, func, types, args=(), kwargs=None):
        if func is torch.ops.aten._local_scalar_dense.default:
            self.count += 1
        return func(*args, **(kwargs or {}))


def test_rssm_loops_and_the_update_read_nothing_back(space, helpers):
    torch.manual_seed(0)
    agent = build_agent(helpers.make_cfg(imag_last=4), space, helpers.act_space)
    batch = agent._to_device(helpers.random_batch(space, B=3, T=8))
    agent.train_step(batch)  # lazy initialisations out of the way

    with ScalarReads() as reads:
        deter, stoch, _, _ = agent.wm.observe(batch)
        with agent.autocast():
            agent.ac.imagine(agent.wm, deter[:, -2].detach(), stoch[:, -2].detach(), grad=True)
    assert reads.count == 0, "the filter or the imagination reads a value back to the host"

    with ScalarReads() as reads:
        out = agent.train_step(batch)
    # one finiteness check of inputs and loss before backward, one of the gradients in the
    # optimiser; the metrics come back in one copy (tolist, not a scalar read)
    assert reads.count == 2, f"{reads.count} scalar reads per update"
    assert out["train/updates"] == 2.0
