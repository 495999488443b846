"""Lap bookkeeping along the centerline: wrap-safe progress, lap times, wrong-way detection."""

from __future__ import annotations


class LapCounter:
    """Integrates the car's arc-length position s into a distance driven since the start.

    Each step's change of s is wrapped into [-L/2, L/2), so crossing the start line in either
    direction counts correctly (racecar_gym's rule: a jump of more than half a lap is a wrap).
    A lap completes each time the distance passes a whole multiple of the track length; its time
    is interpolated within the step. Wrong way: the distance has fallen more than
    `wrong_way_distance` metres below the best distance reached.
    """

    def __init__(self, length: float, wrong_way_distance: float) -> None:
        if length <= 0:
            raise ValueError(f"track length must be > 0, got {length}")
        self.length = length
        self.wrong_way_distance = wrong_way_distance
        self.reset(0.0)

    def reset(self, s: float, t: float = 0.0, distance: float = 0.0) -> None:
        """Start at s, time t, having driven `distance` (m; negative: a grid slot behind the
        start line, so that laps complete at the line)."""
        self.s = s
        self.t = t
        self.distance = distance  # m driven along the track since reset, signed
        self.best = distance
        self.lap_times: list[float] = []
        self._lap_start = t

    def update(self, s: float, t: float) -> float:
        """Advance to position s at time t; return the lap fraction gained (wrap-safe)."""
        ds = (s - self.s + 0.5 * self.length) % self.length - 0.5 * self.length
        before = self.distance
        self.distance += ds
        self.best = max(self.best, self.distance)
        while self.distance >= (self.laps + 1) * self.length:
            target = (self.laps + 1) * self.length
            crossing = self.t + (t - self.t) * (target - before) / (self.distance - before)
            self.lap_times.append(crossing - self._lap_start)
            self._lap_start = crossing
        self.s, self.t = s, t
        return ds / self.length

    @property
    def laps(self) -> int:
        return len(self.lap_times)

    @property
    def progress(self) -> float:
        """Laps driven since the start, fractional (1.0 = one full lap; negative if backwards)."""
        return self.distance / self.length

    @property
    def wrong_way(self) -> bool:
        return self.best - self.distance > self.wrong_way_distance
