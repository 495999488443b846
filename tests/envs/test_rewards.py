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


# -- the racing terms (reward=race) -----------------------------------------------------------


def race_step(**kw):
    from f1exp.envs.rewards import RaceStep

    base = dict(gained=0.0, passes=0, contact_at_fault=False, track_length=300.0)
    base.update(kw)
    return RaceStep(**base)


def test_race_terms_by_hand():
    """Gap closed by 0.4 m at 0.625 per metre -> 0.25; one pass at a bonus of 12.5 -> 12.5, one
    suffered -> -12.5; contact at fault on a 300 m lap at a quarter lap x 1.25 per metre ->
    -93.75, not at fault -> 0."""
    from f1exp.envs.rewards import ContactPenalty, GapReward, OvertakeBonus

    assert 0.625 * GapReward(0.625).race(race_step(gained=0.4)) == pytest.approx(0.25)
    assert 0.625 * GapReward(0.625).race(race_step(gained=-0.2)) == pytest.approx(-0.125)
    assert OvertakeBonus(1.0, bonus=12.5).race(race_step(passes=1)) == 12.5
    assert OvertakeBonus(1.0, bonus=12.5).race(race_step(passes=-1)) == -12.5
    contact = ContactPenalty(1.0, lap_share=0.25, per_metre=1.25)
    assert contact.race(race_step(contact_at_fault=True)) == pytest.approx(-93.75)
    assert contact.race(race_step(contact_at_fault=False)) == 0.0


def test_race_terms_are_zero_in_a_one_car_step_and_paid_by_race():
    from f1exp.envs.rewards import DistanceReward, GapReward, OvertakeBonus

    reward = Reward({"progress": DistanceReward(1.25), "gap": GapReward(0.625),
                     "overtake": OvertakeBonus(1.0, bonus=12.5)})  # fmt: skip
    total, parts = reward(ctx(delta_progress=0.4 / 80.0))
    assert parts == {"progress": pytest.approx(0.5), "gap": 0.0, "overtake": 0.0}
    assert total == pytest.approx(0.5)
    total, parts = reward.race(race_step(gained=0.4, passes=1))
    assert parts == {"gap": pytest.approx(0.25), "overtake": 12.5}
    assert total == pytest.approx(12.75)


def test_the_race_tracker_scripted_two_cars():
    """Car 1 starts 2 m behind car 0 (margin 0.5 m). It closes 0.3 m (gains 0.3; car 0, the
    leader, gains nothing), passes by 1 m (one pass each way; it gains on car 0, the car that
    was ahead, across the pass), then leads, car 0 now measured to it."""
    from f1exp.envs.race_rules import RaceTracker

    tracker = RaceTracker(2, margin=0.5)
    tracker.reset([10.0, 8.0])
    both = [True, True]
    assert tracker.step([10.5, 8.8], both) == [(0.0, 0), (pytest.approx(0.3), 0)]
    assert tracker.step([10.6, 11.6], both) == [(0.0, -1), (pytest.approx(2.7), 1)]
    assert tracker.step([11.0, 11.8], both) == [(pytest.approx(0.2), 0), (0.0, 0)]
    # side by side within the margin: no pass back
    assert tracker.step([12.1, 11.8], both)[0][1] == 0


def test_the_race_tracker_ignores_cars_out_of_the_race():
    from f1exp.envs.race_rules import RaceTracker

    tracker = RaceTracker(2, margin=0.5)
    tracker.reset([10.0, 8.0])
    # car 0 is out (stands): car 1 has no car ahead, and passing it is no overtake
    assert tracker.step([10.0, 12.0], [False, True]) == [(0.0, 0), (0.0, 0)]
