import pytest

from f1exp.envs.laps import LapCounter


def test_forward_across_the_start_line_counts_laps_with_interpolated_times():
    lc = LapCounter(length=10.0, wrong_way_distance=2.0)
    lc.reset(s=9.0, t=0.0)
    t = 0.0
    s = 9.0
    # drive 1 m/s forward for 25 s in 0.5 s steps: laps complete at t = 10 and t = 20
    for _ in range(50):
        t += 0.5
        s = (s + 0.5) % 10.0
        lc.update(s, t)
    assert lc.laps == 2
    assert lc.lap_times == pytest.approx([10.0, 10.0])
    assert lc.progress == pytest.approx(2.5)
    assert not lc.wrong_way


def test_interpolation_inside_a_step():
    lc = LapCounter(length=10.0, wrong_way_distance=2.0)
    lc.reset(s=0.0, t=0.0)
    lc.update(4.0, 1.0)
    lc.update(8.0, 2.0)
    lc.update(2.0, 3.0)  # 8 -> 12 m: the line at 10 m is crossed halfway through the step
    assert lc.lap_times == pytest.approx([2.5])


def test_backwards_across_the_line_is_not_a_lap_and_flags_wrong_way():
    lc = LapCounter(length=10.0, wrong_way_distance=2.0)
    lc.reset(s=1.0)
    deltas = [lc.update(s, t) for t, s in enumerate([0.5, 9.8, 9.0, 8.5], start=1)]
    assert deltas == pytest.approx([-0.05, -0.07, -0.08, -0.05])
    assert lc.laps == 0
    assert lc.progress == pytest.approx(-0.25)
    assert lc.wrong_way


def test_wrong_way_is_relative_to_best_progress():
    lc = LapCounter(length=100.0, wrong_way_distance=2.0)
    lc.reset(s=0.0)
    lc.update(30.0 / 3, 1)
    lc.update(20.0, 2)
    lc.update(18.5, 3)
    assert not lc.wrong_way
    lc.update(17.9, 4)
    assert lc.wrong_way
