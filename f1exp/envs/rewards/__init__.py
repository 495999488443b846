"""Reward terms: one small class per term, summed with weights from conf/reward/*.yaml."""

from f1exp.envs.rewards.terms import (
    ActionRatePenalty,
    CenterlinePenalty,
    CollisionPenalty,
    DistanceReward,
    LapCollisionPenalty,
    ProgressReward,
    RewardTerm,
    StepContext,
    TrackSpeedReward,
)
from f1exp.envs.rewards.total import Reward

__all__ = [
    "ActionRatePenalty",
    "CenterlinePenalty",
    "CollisionPenalty",
    "DistanceReward",
    "LapCollisionPenalty",
    "ProgressReward",
    "Reward",
    "RewardTerm",
    "StepContext",
    "TrackSpeedReward",
]
