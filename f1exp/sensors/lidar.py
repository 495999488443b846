"""The LiDAR model (beam geometry, noise, range limits) and the scan preprocessing.

`preprocess_scan` is the single function that turns a raw scan into the agent's observation; the
simulated env and the ROS 2 driver node both call it, so a policy sees the same thing on the car.
`ScanBatch` measures and pools several cars' scans at once (the multi-car env) with the same
compiled loops, bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def beam_angles(beams: int, fov: float) -> np.ndarray:
    """Raw beam i points at `-fov/2 + i * fov / (beams - 1)` from the heading (rad, float64):
    the formula of the public contract, here once (the sensor and the observation use it)."""
    return -0.5 * fov + np.arange(beams) * (fov / (beams - 1))


@dataclass(frozen=True)
class LidarSensor:
    """A planar scanning LiDAR (Hokuyo UST-10LX class by default, see conf/env/default.yaml).

    Beam i points at `-fov/2 + i * fov / (beams - 1)` from the car's heading (f1tenth_gym's
    convention), from a sensor `offset` metres ahead of base_link (the rear-axle centre).
    """

    beams: int
    fov: float
    max_range: float
    min_range: float
    noise_std: float
    offset: float
    dropout: float = 0.0  # probability that a beam returns nothing (domain randomisation)

    def __post_init__(self) -> None:
        if self.beams < 2:
            raise ValueError(f"env.lidar.beams must be >= 2, got {self.beams}")
        if not 0.0 < self.fov <= 2.0 * np.pi:
            raise ValueError(f"env.lidar.fov must be in (0, 2*pi], got {self.fov}")
        if not 0.0 <= self.min_range < self.max_range:
            raise ValueError(
                f"need 0 <= env.lidar.min_range < env.lidar.max_range, got "
                f"{self.min_range} and {self.max_range}"
            )
        if self.noise_std < 0.0:
            raise ValueError(f"env.lidar.noise_std must be >= 0, got {self.noise_std}")
        if not 0.0 <= self.dropout <= 1.0:
            raise ValueError(f"the LiDAR dropout must be in [0, 1], got {self.dropout}")

    @property
    def angle_increment(self) -> float:
        return self.fov / (self.beams - 1)

    def angles(self) -> np.ndarray:
        """Beam angles relative to the heading, radians, shape (beams,)."""
        return beam_angles(self.beams, self.fov)

    def measure(self, true_ranges: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """What the sensor reports for exact ray-cast distances: Gaussian noise, dropped beams
        (no return: they read max_range, as a driver reads a missing return), then clipping.
        A new float64 array: the caller's stays exact. The draws, in this order: one standard
        normal per beam (noise_std > 0), one uniform per beam (dropout > 0)."""
        truth = np.ascontiguousarray(true_ranges, dtype=np.float64)  # one compiled signature
        noise, dropped = _NO_NOISE, _NO_DROPOUT
        if self.noise_std > 0.0:
            noise = rng.standard_normal(truth.size)
        if self.dropout > 0.0:
            dropped = rng.random(truth.size) < self.dropout
        std, low, high = float(self.noise_std), float(self.min_range), float(self.max_range)
        flat = _noisy_clipped(truth.reshape(-1), noise, std, dropped, low, high)
        return flat.reshape(truth.shape)


class ScanBatch:
    """Several cars' `sensors[k].measure(true_ranges[k], rngs[k])` and the `preprocess_scan` of
    each (`downsample`, `max_range`: the observation's pooling, the same for every car) in one
    compiled call per step (a multi-car env's cars: one call instead of two per car). The same
    numbers as one car at a time, from the same draws of each car's generator in the same order.
    Built for one set of sensors (an episode's: domain randomisation draws them at reset)."""

    def __init__(self, sensors: list[LidarSensor], downsample: int, max_range: float) -> None:
        beams = {s.beams for s in sensors}
        if len(beams) != 1 or beams.pop() % downsample:
            raise ValueError(
                f"a ScanBatch needs sensors of one beam count that downsample={downsample} "
                f"divides, got {[s.beams for s in sensors]}"
            )
        self.sensors = list(sensors)
        self.downsample, self.max_range = int(downsample), float(max_range)
        self.noisy = [k for k, s in enumerate(sensors) if s.noise_std > 0.0]
        self.lossy = [k for k, s in enumerate(sensors) if s.dropout > 0.0]
        self.std = np.array([s.noise_std for s in sensors], dtype=np.float64)
        self.low = np.array([s.min_range for s in sensors], dtype=np.float64)
        self.high = np.array([s.max_range for s in sensors], dtype=np.float64)
        cars = len(sensors)
        self._no_noise, self._no_dropout = np.empty((cars, 0)), np.empty((cars, 0), np.bool_)

    def measure(self, true_ranges: np.ndarray, rngs: list) -> tuple[np.ndarray, np.ndarray]:
        """(measured (cars, beams) float64, pooled (cars, beams // downsample) float32)."""
        truth = np.ascontiguousarray(true_ranges, dtype=np.float64)
        noise, dropped = self._no_noise, self._no_dropout
        if self.noisy:  # measure's draws, in its order for each car: noise, then dropout
            noise = np.zeros(truth.shape)
            for k in self.noisy:
                noise[k] = rngs[k].standard_normal(truth.shape[1])
        if self.lossy:
            dropped = np.zeros(truth.shape, np.bool_)
            for k in self.lossy:
                dropped[k] = rngs[k].random(truth.shape[1]) < self.sensors[k].dropout
        return _measured_and_pooled(
            truth, noise, self.std, dropped, self.low, self.high, self.downsample, self.max_range
        )


# The kernel's "no noise" and "no dropped beams" (empty arrays: one compiled signature).
_NO_NOISE = np.empty(0, np.float64)
_NO_DROPOUT = np.empty(0, np.bool_)


def preprocess_scan(ranges: np.ndarray, max_range: float, downsample: int) -> np.ndarray:
    """Raw scan (metres) -> observation in [0, 1], shape (len(ranges) // downsample,), float32.

    Cleaning follows what a driver must assume of a real sensor: NaN (no return) and +inf (beyond
    range) read as max_range, negative or -inf values (driver errors) read as 0 (an obstacle at
    the sensor: the safe assumption). Downsampling takes the minimum of each group of `downsample`
    neighbouring beams, so a thin obstacle is never averaged away.
    """
    if downsample < 1:
        raise ValueError(f"env.lidar.downsample must be >= 1, got {downsample}")
    r = np.asarray(ranges)
    if r.ndim != 1:
        raise ValueError(f"a scan must be 1-D, got shape {r.shape}")
    if r.shape[0] % downsample:
        raise ValueError(
            f"env.lidar.downsample={downsample} must divide the beam count {r.shape[0]}"
        )
    # Pool first, then clean the pooled values: fmin skips NaN, so a group's minimum is its
    # smallest number (NaN only if all are NaN), and cleaning commutes with the minimum: the same
    # result as cleaning every beam first, at a tenth of the work. Compiled (scan_kernels).
    # float64, one compiled signature: exact from float32, and the minimum the same
    return _min_pool(np.ascontiguousarray(r, dtype=np.float64), int(downsample), float(max_range))


# The compiled kernels (scan_kernels.py), imported at their first call: numba's import takes
# about a second, and `import f1exp` must stay quick. Each stub then puts the kernel in its place.
def _noisy_clipped(*args):
    global _noisy_clipped
    from f1exp.sensors.scan_kernels import noisy_clipped as _noisy_clipped

    return _noisy_clipped(*args)


def _min_pool(*args):
    global _min_pool
    from f1exp.sensors.scan_kernels import min_pool as _min_pool

    return _min_pool(*args)


def _measured_and_pooled(*args):
    global _measured_and_pooled
    from f1exp.sensors.scan_kernels import measured_and_pooled as _measured_and_pooled

    return _measured_and_pooled(*args)
