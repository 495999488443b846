"""Reward terms: one small class per term, summed with weights from conf/reward/*.yaml."""

from f1exp.envs.rewards.terms import (
    ActionRatePenalty,
    CenterlinePenalty,
    CollisionPenalty,
    ContactPenalty,
    DistanceReward,
    GapReward,
    LapCollisionPenalty,
    OvertakeBonus,
    ProgressReward,
    RaceStep,
    RaceTerm,
    RewardTerm,
    StepContext,
    TrackSpeedReward,
)
from f1exp.envs.rewards.total import Reward

__all__ = [
    "ActionRatePenalty",
    "CenterlinePenalty",
    "CollisionPenalty",
    "ContactPenalty",
    "DistanceReward",
    "GapReward",
    "LapCollisionPenalty",
    "OvertakeBonus",
    "ProgressReward",
    "RaceStep",
    "RaceTerm",
    "Reward",
    "RewardTerm",
    "StepContext",
    "TrackSpeedReward",
]
