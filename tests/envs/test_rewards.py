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
