import numpy as np
import pytest

from f1exp.envs.rewards import (
    ActionRatePenalty,
    CenterlinePenalty,
    CollisionPenalty,
    ProgressReward,
    Reward,
    StepContext,
    TrackSpeedReward,
)


def ctx(**kw):
    base = dict(
        delta_progress=0.01,
        track_length=80.0,
        dt=0.04,
        speed=3.0,
        heading_error=np.pi / 3,
        lateral=-0.55,
        half_width=1.1,
        collision=False,
        action=np.array([0.5, 0.2]),
        prev_action=np.array([0.1, 0.5]),
    )
    base.update(kw)
    return StepContext(**base)


def test_terms_by_hand():
    c = ctx()
    assert ProgressReward(100.0)(c) == pytest.approx(0.01)
    assert TrackSpeedReward(1.0)(c) == pytest.approx(3.0 * 0.5 * 0.04)
    assert CenterlinePenalty(1.0)(c) == pytest.approx(-0.25 * 0.04)
    assert ActionRatePenalty(1.0)(c) == pytest.approx(-(0.4**2 + 0.3**2))
    assert CollisionPenalty(1.0, penalty=10.0)(c) == 0.0
    assert CollisionPenalty(1.0, penalty=10.0)(ctx(collision=True)) == -10.0


def test_weighted_sum_and_parts():
    reward = Reward(
        {
            "progress": ProgressReward(100.0),
            "collision": CollisionPenalty(2.0, penalty=10.0),
            "action_rate": ActionRatePenalty(0.01),
        }
    )
    total, parts = reward(ctx(collision=True))
    assert parts["progress"] == pytest.approx(1.0)
    assert parts["collision"] == pytest.approx(-20.0)
    assert parts["action_rate"] == pytest.approx(-0.0025)
    assert total == pytest.approx(1.0 - 20.0 - 0.0025)


def test_empty_reward_is_an_error():
    with pytest.raises(ValueError, match="reward.terms"):
        Reward({})


def test_distance_reward_pays_per_metre_whatever_the_track_length():
    """0.32 m gained (8 m/s for 40 ms) on an 80 m and a 550 m lap: ProgressReward pays 100 x
    the lap fraction, 0.4 and 0.0582; DistanceReward at 1.25 per metre 0.4 on both."""
    from f1exp.envs.rewards import DistanceReward

    for length, progress in ((80.0, 0.4), (550.0, 100 * 0.32 / 550)):
        c = ctx(delta_progress=0.32 / length, track_length=length)
        assert 100.0 * ProgressReward(100.0)(c) == pytest.approx(progress)
        assert 1.25 * DistanceReward(1.25)(c) == pytest.approx(0.4)


@pytest.mark.parametrize("straight", [10.0, 200.0])
def test_reward_distance_in_the_env_is_the_metres_driven_along_the_straight(straight):
    """On an oval's bottom straight the centerline runs along +x: each step's progress term
    is 1.25 x the x distance driven, on a 51 m and a 431 m lap alike."""
    import f1exp

    env = f1exp.make_env("track=oval", "sim=single_track", "reward=distance",
                         f"track.straight_length={straight}")  # fmt: skip
    _, info = env.reset(seed=0, options={"pose": [0.0, -5.0, 0.0]})
    x0 = info["pose"][0]
    for _ in range(20):
        _, _, _, _, info = env.step(np.array([0.0, 0.0]))
        x1 = info["pose"][0]
        assert info["reward_terms"]["progress"] == pytest.approx(1.25 * (x1 - x0), abs=1e-9)
        x0 = x1
    assert x0 > 1.0


def test_a_crash_priced_in_laps():
    """Spielberg's 341 m lap at 1.25 per metre pays 426.25: half a lap's crash costs 213.125,
    21 x the fixed penalty of 10."""
    from f1exp.envs.rewards import LapCollisionPenalty

    crash = LapCollisionPenalty(1.0, lap_share=0.5, per_metre=1.25)
    assert crash(ctx(track_length=341.0)) == 0.0
    assert crash(ctx(track_length=341.0, collision=True)) == pytest.approx(-213.125)
    assert crash(ctx(track_length=682.0, collision=True)) == pytest.approx(-426.25)


def test_the_lap_crash_preset_composes_to_the_lap_penalty():
    from hydra.utils import instantiate

    from f1exp.config import compose
    from f1exp.envs.rewards import LapCollisionPenalty

    cfg = compose(["reward=distance_lap_crash"])
    reward = Reward({name: instantiate(term) for name, term in cfg.reward.terms.items()})
    assert "collision" not in reward.terms  # null: off
    crash = reward.terms["crash"]
    assert isinstance(crash, LapCollisionPenalty) and crash.per_metre == 1.25
    total, parts = reward(ctx(track_length=400.0, collision=True, delta_progress=0.0))
    assert parts["crash"] == pytest.approx(-0.5 * 400.0 * 1.25)
