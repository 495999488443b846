"""The reward terms. Each sees one `StepContext` and returns its unweighted value; a racing
term (`RaceTerm`) sees one `RaceStep` of the multi-car env instead, and is zero for one car."""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np


class StepContext(NamedTuple):
    """What happened in one env step, in the track's frame. (Immutable; a NamedTuple rather
    than a frozen dataclass: built every step, at a third of the cost.)"""

    delta_progress: float  # lap fraction gained this step (wrap-safe, negative when backwards)
    track_length: float  # m
    dt: float  # s, control period
    speed: float  # m/s, signed along the heading
    heading_error: float  # rad, car heading minus centerline heading, wrapped to [-pi, pi)
    lateral: float  # m, > 0 = left of the centerline
    half_width: float  # m, road half-width on the car's side
    collision: bool
    action: np.ndarray  # normalised action taken this step
    prev_action: np.ndarray  # the one before it


class RewardTerm(ABC):
    def __init__(self, weight: float) -> None:
        self.weight = weight

    @abstractmethod
    def __call__(self, ctx: StepContext) -> float:
        """The term's unweighted value for this step."""


class ProgressReward(RewardTerm):
    """racecar_gym's maximize_progress: lap fraction gained (x weight, e.g. 100 per lap)."""

    def __call__(self, ctx: StepContext) -> float:
        return ctx.delta_progress


class DistanceReward(RewardTerm):
    """Metres gained along the centerline: lap fraction gained x track length (wrap-safe).

    ProgressReward pays a lap the same on an 80 m and a 550 m track, so a metre on the long one
    is worth 7 x less and returns are not comparable between tracks. Paying per metre instead
    makes the reward per second the speed along the track on every track: returns per unit
    time are comparable, and a 550 m lap pays 550 / 80 = 6.9 x an 80 m one, as it takes about
    that much longer to drive. (Dividing by a fixed reference length instead would only rescale
    ProgressReward: still per lap, not per metre.)
    """

    def __call__(self, ctx: StepContext) -> float:
        return ctx.delta_progress * ctx.track_length


class CollisionPenalty(RewardTerm):
    """-penalty on every step that ends touching a wall."""

    def __init__(self, weight: float, penalty: float) -> None:
        super().__init__(weight)
        self.penalty = penalty

    def __call__(self, ctx: StepContext) -> float:
        return -self.penalty if ctx.collision else 0.0


class LapCollisionPenalty(RewardTerm):
    """-(the distance reward of `lap_share` of this track's lap) on a step that ends touching a
    wall: a crash priced in laps, not in a fixed number.

    With CollisionPenalty's fixed 10 a crash costs about 8 m of DistanceReward (about 1 s of
    driving) plus the discounted future the episode loses; a lap is 250-550 m. A policy 10 %
    faster that crashes on a third of its laps then earns more than a safe one. Priced at
    `lap_share` of a lap (x `per_metre`, the distance term's weight, so both are in the same
    unit), a crash costs what it costs in a race: the lap.
    """

    def __init__(self, weight: float, lap_share: float, per_metre: float) -> None:
        super().__init__(weight)
        self.lap_share, self.per_metre = lap_share, per_metre

    def __call__(self, ctx: StepContext) -> float:
        return -self.lap_share * ctx.track_length * self.per_metre if ctx.collision else 0.0


class TrackSpeedReward(RewardTerm):
    """Metres gained along the centerline: speed projected on the track direction, times dt."""

    def __call__(self, ctx: StepContext) -> float:
        return ctx.speed * math.cos(ctx.heading_error) * ctx.dt


class CenterlinePenalty(RewardTerm):
    """-(lateral / half-width)^2 per second: zero on the centerline, -dt at the wall."""

    def __call__(self, ctx: StepContext) -> float:
        return -((ctx.lateral / ctx.half_width) ** 2) * ctx.dt


class ActionRatePenalty(RewardTerm):
    """-||a_t - a_{t-1}||^2: discourages chattering commands."""

    def __call__(self, ctx: StepContext) -> float:
        # plain floats: two components, where numpy's per-call overhead is most of the cost
        now, before = np.asarray(ctx.action).tolist(), np.asarray(ctx.prev_action).tolist()
        return -sum((a - b) ** 2 for a, b in zip(now, before, strict=True))


# -- racing terms: what a step did to the car's race against the others -----------------------


class RaceStep(NamedTuple):
    """One car's step of a race, from the multi-car env (f1exp.envs.race_rules.RaceTracker)."""

    gained: float  # m gained this step on the car that was directly ahead before it (0: leading)
    passes: int  # overtakes made this step minus overtakes suffered (race.overtake_margin)
    contact_at_fault: bool  # in a car-car contact at fault (race.fault_speed)
    track_length: float  # m


class RaceTerm(RewardTerm):
    """A term paid on the race, not on one car's step: `race(step)`. In a one-car env (no car
    ahead, none to pass or touch) it is zero: it is logged as 0 and the car trains as if it
    were off. The multi-car env (and the opponents env over it) pays it from `race`."""

    def __call__(self, ctx: StepContext) -> float:
        return 0.0

    @abstractmethod
    def race(self, step: RaceStep) -> float:
        """The term's unweighted value for this step of the race."""


class GapReward(RaceTerm):
    """Metres gained this step on the car directly ahead (its lead in laps driven, in metres,
    shrinking): own progress minus that car's. Zero for the leader, so catching a car pays on
    top of the distance term and a car pulling away costs; once a car is passed the next one
    ahead is the reference (no jump: the gap's change is measured to the same car)."""

    def race(self, step: RaceStep) -> float:
        return step.gained


class OvertakeBonus(RaceTerm):
    """+bonus per overtake made, -bonus per overtake suffered (passes as race_rules counts
    them, by race.overtake_margin). Paying both ways keeps a pass from being farmed: letting a
    car by to pass it again earns nothing."""

    def __init__(self, weight: float, bonus: float) -> None:
        super().__init__(weight)
        self.bonus = bonus

    def race(self, step: RaceStep) -> float:
        return self.bonus * step.passes


class ContactPenalty(RaceTerm):
    """-(the distance reward of `lap_share` of a lap) on a step in a car-car contact at fault
    (race_rules' fault: the car whose velocity points into the other): causing contact priced
    in laps, as LapCollisionPenalty prices a crash. The car hit (not at fault) pays nothing."""

    def __init__(self, weight: float, lap_share: float, per_metre: float) -> None:
        super().__init__(weight)
        self.lap_share, self.per_metre = lap_share, per_metre

    def race(self, step: RaceStep) -> float:
        if not step.contact_at_fault:
            return 0.0
        return -self.lap_share * step.track_length * self.per_metre
