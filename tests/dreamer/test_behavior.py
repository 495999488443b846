import numpy as np
import pytest
import torch

from f1exp.dreamer.behavior import PercentileNormalizer, lambda_return


def test_lambda_return_four_steps_with_a_termination_by_hand():
    # One sequence of L = 5 states; the returns R_0..R_3 by the recursion
    #   R_t = r_{t+1} + g (1 - d_{t+1}) [(1 - lam) v_{t+1} + lam R_{t+1}],  R_4 = v_4,
    # where d_3 = 1: nothing after state 3 counts.
    r = [0.0, 1.0, 2.0, 3.0, 4.0]
    v = [10.0, 20.0, 30.0, 40.0, 50.0]
    d = [0.0, 0.0, 0.0, 1.0, 0.0]
    g, lam = 0.9, 0.8
    R4 = v[4]
    R3 = r[4] + g * (1 - d[4]) * ((1 - lam) * v[4] + lam * R4)
    R2 = r[3] + g * (1 - d[3]) * ((1 - lam) * v[3] + lam * R3)  # = r_3 = 3
    R1 = r[2] + g * (1 - d[2]) * ((1 - lam) * v[2] + lam * R2)
    R0 = r[1] + g * (1 - d[1]) * ((1 - lam) * v[1] + lam * R1)
    assert R2 == 3.0
    out = lambda_return(
        torch.tensor([r]), torch.tensor([v]), torch.tensor([d]), torch.zeros(1, 5), g, lam
    )
    assert out.shape == (1, 4)
    assert out[0].tolist() == pytest.approx([R0, R1, R2, R3])
    # Numerically: R3 = 4 + 0.9 x 50 = 49, R1 = 2 + 0.9 (0.2 x 30 + 0.8 x 3) = 9.56.
    assert [R3, R1] == pytest.approx([49.0, 9.56])


def test_lambda_return_stops_at_an_episode_end_and_bootstraps_there():
    # last_2 = 1: R_1 = r_2 + g v_2 exactly, whatever follows step 2.
    r = torch.tensor([[0.0, 1.0, 2.0, 100.0]])
    v = torch.tensor([[5.0, 6.0, 7.0, 1000.0]])
    last = torch.tensor([[0.0, 0.0, 1.0, 0.0]])
    out = lambda_return(r, v, torch.zeros_like(r), last, 0.5, 0.9)
    assert out[0, 1].item() == pytest.approx(2.0 + 0.5 * 7.0)


def test_lambda_one_is_the_discounted_monte_carlo_return_and_zero_is_td():
    r = torch.tensor([[0.0, 1.0, 1.0, 1.0]])
    v = torch.tensor([[0.0, 2.0, 4.0, 8.0]])
    z = torch.zeros_like(r)
    mc = lambda_return(r, v, z, z, 0.5, 1.0)[0, 0].item()
    assert mc == pytest.approx(1 + 0.5 * (1 + 0.5 * (1 + 0.5 * 8)))
    td = lambda_return(r, v, z, z, 0.5, 0.0)[0].tolist()
    assert td == pytest.approx([1 + 0.5 * 2, 1 + 0.5 * 4, 1 + 0.5 * 8])


def test_percentile_normaliser_ema_and_floor():
    x = torch.arange(101, dtype=torch.float32)  # percentiles 5 and 95 are 5 and 95
    lo, hi = np.percentile(x.numpy(), [5, 95])
    norm = PercentileNormalizer(rate=0.01, limit=1.0, perclo=5.0, perchi=95.0)
    stats = norm.candidate(x)
    assert stats.tolist() == pytest.approx([0.01 * lo, 0.01 * hi])
    # EMA from zero: range 0.9 after one update, below the floor of 1.
    assert norm.scale(stats).item() == pytest.approx(1.0)
    assert norm.stats.tolist() == [0.0, 0.0]  # candidate does not store
    norm.commit(stats)
    for _ in range(2000):
        norm.commit(norm.candidate(x))
    assert norm.scale().item() == pytest.approx(hi - lo, rel=1e-3)
    once = PercentileNormalizer(rate=1.0, limit=1.0, perclo=5.0, perchi=95.0)
    assert once.scale(once.candidate(x * 0.001)).item() == 1.0  # max(1, S)
