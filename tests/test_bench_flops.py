"""experiments/bench_peers.py counts each side's work per update in FLOPs: checked on a layer
whose forward and backward FLOPs are known by hand."""

import torch


def test_a_linear_layer_costs_2mkn_forward_and_4mkn_backward(experiment_script, monkeypatch):
    monkeypatch.syspath_prepend(str(experiment_script("synthetic").path.parent))
    bench = experiment_script("bench_peers")
    m, k, n = 8, 5, 3
    layer = torch.nn.Linear(k, n)
    x = torch.randn(m, k, requires_grad=True)
    assert bench.count_flops(lambda: layer(x)) == 2 * m * k * n
    # backward: the gradient of the input (m x n @ n x k) and of the weight (n x m @ m x k)
    assert bench.count_flops(lambda: layer(x).sum().backward()) == 6 * m * k * n
    with torch.no_grad():
        assert bench.count_flops(lambda: torch.relu(layer(x))) == 2 * m * k * n  # not elementwise
