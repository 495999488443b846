"""Put any LaserScan onto the beams the policy was trained with, by angle.

A real car's LiDAR may have a different beam count, field of view or direction of rotation than
the model's `LidarSensor`. Scans whose beams lie within `angle_tolerance` of the model's are
passed through untouched. Otherwise, with `mode="resample"`, each model beam takes the minimum
of the scan beams nearest to it in angle (min, as in `preprocess_scan`, so a thin obstacle is
never lost), and a model beam no scan beam falls onto (a sparser or narrower scan) copies the
scan beam closest in angle. With `mode="refuse"` such scans are dropped, so the driver's
watchdog stops the car. Either way one log line reports each change of scan geometry.

The minimum skips NaN (np.fmin): a NaN beam reads as max range in `preprocess_scan`, and
min(max range, x) = x for every other beam, so cleaning after pooling equals cleaning before.
"""

from __future__ import annotations

import logging

import numpy as np

MODES = ("resample", "refuse")
log = logging.getLogger(__name__)


class ScanMatcher:
    def __init__(self, model_angles: np.ndarray, mode: str, angle_tolerance: float) -> None:
        if mode not in MODES:
            raise ValueError(f"ros.driver.scan_mismatch must be one of {MODES}, got {mode!r}")
        if angle_tolerance < 0:
            raise ValueError(f"ros.driver.angle_tolerance must be >= 0, got {angle_tolerance}")
        self.model_angles = np.asarray(model_angles, dtype=np.float64)
        self.step = float(self.model_angles[1] - self.model_angles[0])
        self.mode = mode
        self.tolerance = angle_tolerance
        self._geometry: tuple | None = None
        self._plan: str | tuple[np.ndarray, ...] | None = None

    def match(self, ranges: np.ndarray, angle_min: float, angle_increment: float) -> np.ndarray:
        """The scan on the model's beams, or None when it is refused."""
        geometry = (len(ranges), float(angle_min), float(angle_increment))
        key = tuple(None if v != v else v for v in geometry)  # NaN equals NaN here
        if key != self._geometry:
            changed = self._geometry is not None
            self._geometry = key
            self._plan = self._make_plan(*geometry, changed=changed)
        if self._plan is None:
            return None
        if self._plan == "identity":
            return ranges
        bins, beams, empty, nearest = self._plan
        out = np.full(len(self.model_angles), np.nan, dtype=np.float32)
        np.fmin.at(out, bins, ranges[beams])
        out[empty] = ranges[nearest]
        return out

    def _describe(self, n: int, first: float, step: float) -> str:
        return f"{n} beams from {first:+.4f} rad every {step:.6f} rad"

    def _make_plan(self, n: int, angle_min: float, increment: float, changed: bool):
        model = self._describe(len(self.model_angles), self.model_angles[0], self.step)
        scan = self._describe(n, angle_min, increment)
        if n < 1 or not np.isfinite(angle_min) or not np.isfinite(increment):
            log.error("refusing scans of %s: not a usable geometry (model: %s)", scan, model)
            return None
        if n > 1 and increment == 0.0:
            log.error("refusing scans of %s: zero angle_increment (model: %s)", scan, model)
            return None
        angles = angle_min + increment * np.arange(n)
        if not np.all(np.abs(angles) <= 2.0 * np.pi):  # one turn either way covers any scanner
            log.error("refusing scans of %s: angles beyond +-2 pi (model: %s)", scan, model)
            return None
        if n == len(self.model_angles):
            error = float(np.max(np.abs(angles - self.model_angles)))
            if error <= self.tolerance:
                if changed:
                    log.info("scans of %s match the model's beams", scan)
                return "identity"
        if self.mode == "refuse":
            log.error(
                "refusing scans of %s: the model expects %s (ros.driver.scan_mismatch=refuse)",
                scan,
                model,
            )
            return None
        bins = np.rint((angles - self.model_angles[0]) / self.step).astype(np.int64)
        beams = np.flatnonzero((bins >= 0) & (bins < len(self.model_angles)))
        empty = np.setdiff1d(np.arange(len(self.model_angles)), bins[beams])
        # Closest scan beam (by angle) to each uncovered model beam.
        nearest = np.rint((self.model_angles[empty] - angle_min) / (increment or 1.0))
        nearest = np.clip(nearest, 0, n - 1).astype(np.int64)
        log.warning(
            "scans of %s differ from the model's %s: resampling by angle "
            "(ros.driver.scan_mismatch=resample)",
            scan,
            model,
        )
        return bins[beams], beams, empty, nearest
