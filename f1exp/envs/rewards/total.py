"""The weighted sum of the configured reward terms."""

from __future__ import annotations

from collections.abc import Mapping

from f1exp.envs.rewards.terms import RaceStep, RaceTerm, RewardTerm, StepContext


class Reward:
    def __init__(self, terms: Mapping[str, RewardTerm | None]) -> None:
        # a term set to null is off (reward.terms.action_rate=null, or a preset replacing one)
        terms = {name: term for name, term in terms.items() if term is not None}
        if not terms:
            raise ValueError("reward.terms is empty: configure at least one reward term")
        for name, term in terms.items():
            if not isinstance(term, RewardTerm):
                raise TypeError(f"reward.terms.{name} is not a RewardTerm: {type(term).__name__}")
        self.terms = dict(terms)
        self.race_terms = {n: t for n, t in self.terms.items() if isinstance(t, RaceTerm)}

    def __call__(self, ctx: StepContext) -> tuple[float, dict[str, float]]:
        """Total reward and each weighted term (for logging as reward/<name>); the race
        terms are 0 here: `race` pays them."""
        parts = {name: term.weight * term(ctx) for name, term in self.terms.items()}
        return float(sum(parts.values())), parts

    def race(self, step: RaceStep) -> tuple[float, dict[str, float]]:
        """The race terms' total and each weighted one, for one car's step of a race."""
        parts = {name: term.weight * term.race(step) for name, term in self.race_terms.items()}
        return float(sum(parts.values())), parts
