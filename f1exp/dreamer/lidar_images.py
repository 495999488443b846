"""Images of the 1-D LiDAR observation, rasterised in torch inside the image encoders.

The env and the replay keep the compact scan (key `lidar`: range / env.lidar.max_range in [0, 1],
one value per min-pooled group of `downsample` raw beams); the encoders turn a batch of scans into
images here, without gradients (a range bin or a pixel index is a step function of the range).

Geometry: the observation contract's `ObservedScan` (f1exp.sensors.observation), which the
encoders build from their `lidar: ${env.lidar}` node: raw beam i points at
-fov/2 + i fov / (beams - 1) from the heading, from a sensor `offset` metres ahead of base_link;
an observed beam stands for its group of raw beams, so its angle is the mean of theirs. A
reading of exactly max range (1.0) is "no return within range" (the preprocessing maps NaN and
+inf there, the sensor model clips there): the beam is free all the way and hits nothing.

- `PolarImage`: (1, bins, L), pixel (r, j) for range bin r of beam j, bins uniform in the
  normalised range: bin r covers [r / bins, (r + 1) / bins). Values: `free` before the hit bin,
  `hit` in it, `occluded` behind it.
- `BirdsEyeGrid`: (1, rows, cols) Cartesian grid around the sensor (or base_link), x forward,
  y left; row 0 is the far edge x = x_max, column 0 the left edge y = y_max (the view from above
  with the car pointing up). Each hit lands in the pixel that contains it; optionally the pixels
  whose centres lie before the hit along their beam's angular sector are marked free.
- `ScanProfile`: (1, L), the scan itself as a one-channel signal for 1-D convolutions.
"""

from __future__ import annotations

import numpy as np
import torch
from torch import nn

from f1exp.sensors.observation import ObservedScan


class ScanRaster(nn.Module):
    """Base of the conversions: (N, L) scan -> (N, *shape) float32, no parameters, no gradient."""

    shape: tuple[int, ...]

    def __init__(self, geometry: ObservedScan):
        super().__init__()
        self.geometry = geometry

    def _check(self, scan: torch.Tensor) -> None:
        L = self.geometry.observed_beams
        if scan.dim() != 2 or scan.shape[1] != L:
            raise ValueError(
                f"{type(self).__name__} expects scans shaped (N, {L}) (env.lidar.beams / "
                f"env.lidar.downsample), got {tuple(scan.shape)}"
            )


class ScanProfile(ScanRaster):
    """The normalised scan as a one-channel 1-D signal (N, 1, L), for convolutions over beams."""

    def __init__(self, geometry: ObservedScan):
        super().__init__(geometry)
        self.shape = (1, geometry.observed_beams)

    @torch.no_grad()
    def forward(self, scan: torch.Tensor) -> torch.Tensor:
        self._check(scan)
        return scan.detach().float().unsqueeze(1)


class PolarImage(ScanRaster):
    """(N, L) scan -> (N, 1, bins, L) range image; see the module docstring."""

    def __init__(self, geometry: ObservedScan, bins: int, free: float, hit: float, occluded: float):
        super().__init__(geometry)
        if bins < 1:
            raise ValueError(f"encoder.image.bins must be >= 1, got {bins}")
        self.bins = bins
        self.free, self.hit, self.occluded = float(free), float(hit), float(occluded)
        self.shape = (1, bins, geometry.observed_beams)
        self.register_buffer("bin_index", torch.arange(bins).view(1, bins, 1), persistent=False)

    @torch.no_grad()
    def hit_bins(self, scan: torch.Tensor) -> torch.Tensor:
        """(N, L) long: the range bin of each beam's hit, `bins` for no return within range."""
        self._check(scan)
        return torch.floor(scan.float().clamp(0.0, 1.0) * self.bins).long()

    @torch.no_grad()
    def forward(self, scan: torch.Tensor) -> torch.Tensor:
        hit = self.hit_bins(scan).unsqueeze(1)  # (N, 1, L)
        image = torch.where(self.bin_index < hit, self.free, self.occluded).float()
        return image.masked_fill_(self.bin_index == hit, self.hit).unsqueeze(1)


class BirdsEyeGrid(ScanRaster):
    """(N, L) scan -> (N, 1, rows, cols) occupancy grid; see the module docstring.

    The free-space fill is a gather instead of a ray march: each pixel centre knows, once, its
    distance and the beam whose angular sector holds it, and is free in a scan where that beam
    reaches further. Hits are then scattered over it in one call into the flattened batch of
    grids (so a hit wins over free space); out-of-grid hits and beams without a return go to one
    spare cell past the end, which is cut off.
    """

    def __init__(
        self,
        geometry: ObservedScan,
        rows: int,
        cols: int,
        x_min: float,
        x_max: float,
        y_min: float,
        y_max: float,
        origin: str,
        ray_fill: bool,
        unknown: float,
        free: float,
        hit: float,
    ):
        super().__init__(geometry)
        if rows < 1 or cols < 1:
            raise ValueError(f"encoder.image.rows and cols must be >= 1, got {rows} x {cols}")
        if not (x_min < x_max and y_min < y_max):
            raise ValueError(
                f"encoder.image extent must have x_min < x_max and y_min < y_max, got "
                f"x [{x_min}, {x_max}], y [{y_min}, {y_max}]"
            )
        if origin not in ("sensor", "base_link"):
            raise ValueError(f"encoder.image.origin = {origin!r}: use sensor | base_link")
        self.rows, self.cols = rows, cols
        self.x_max, self.y_max = float(x_max), float(y_max)
        self.dx, self.dy = (x_max - x_min) / rows, (y_max - y_min) / cols
        self.ray_fill = ray_fill
        self.shape = (1, rows, cols)
        # The grid's origin in the sensor frame: base_link is `offset` behind the sensor.
        self.sensor_x = geometry.offset if origin == "base_link" else 0.0
        angles = geometry.angles()
        self.register_buffer("cos", torch.tensor(np.cos(angles), dtype=torch.float32), False)
        self.register_buffer("sin", torch.tensor(np.sin(angles), dtype=torch.float32), False)
        self.unknown, self.free, self.hit = float(unknown), float(free), float(hit)
        beam, dist, inside = self._pixel_beams(angles)
        self.register_buffer("pixel_beam", beam, False)
        self.register_buffer("pixel_range", dist, False)
        self.register_buffer("pixel_in_fov", inside, False)

    def _pixel_beams(self, angles: np.ndarray):
        """For every pixel centre: the observed beam whose sector holds it, its normalised
        distance from the sensor, and whether it is inside the field of view."""
        x = self.x_max - (np.arange(self.rows) + 0.5) * self.dx - self.sensor_x
        y = self.y_max - (np.arange(self.cols) + 0.5) * self.dy
        px, py = np.meshgrid(x, y, indexing="ij")
        phi = np.arctan2(py, px).ravel()
        step = self.geometry.angle_increment()
        beam = np.rint((phi - angles[0]) / step).astype(np.int64)
        inside = (beam >= 0) & (beam < len(angles))
        beam = np.clip(beam, 0, len(angles) - 1)
        # Sector test against the beam's own angle (guards the fov edges, half a beam wide).
        off = np.angle(np.exp(1j * (phi - angles[beam])))
        inside &= np.abs(off) <= 0.5 * step
        dist = np.hypot(px, py).ravel() / self.geometry.max_range
        return (
            torch.tensor(beam),
            torch.tensor(dist, dtype=torch.float32),
            torch.tensor(inside),
        )

    @torch.no_grad()
    def hit_pixels(self, scan: torch.Tensor) -> torch.Tensor:
        """(N, L) long: the flat pixel index (row * cols + col) of each hit, rows * cols where
        the beam has no return within range or its hit falls outside the grid."""
        self._check(scan)
        scan = scan.float().clamp(0.0, 1.0)
        r = scan * self.geometry.max_range
        x = r * self.cos + self.sensor_x
        y = r * self.sin
        row = torch.floor((self.x_max - x) / self.dx).long()
        col = torch.floor((self.y_max - y) / self.dy).long()
        valid = (scan < 1.0) & (row >= 0) & (row < self.rows) & (col >= 0) & (col < self.cols)
        return torch.where(valid, row * self.cols + col, self.rows * self.cols)

    @torch.no_grad()
    def forward(self, scan: torch.Tensor) -> torch.Tensor:
        idx = self.hit_pixels(scan)
        N, P = scan.shape[0], self.rows * self.cols
        flat = torch.full((N * P + 1,), self.unknown, device=scan.device)
        if self.ray_fill:
            reach = scan.float()[:, self.pixel_beam]  # (N, P) range of each pixel's beam
            free = self.pixel_in_fov & (self.pixel_range < reach)
            flat[:-1].view(N, P).masked_fill_(free, self.free)
        offsets = torch.arange(N, device=scan.device).unsqueeze(1) * P
        idx = torch.where(idx < P, idx + offsets, N * P)
        flat.scatter_(0, idx.flatten(), self.hit)
        return flat[:-1].view(N, 1, self.rows, self.cols)
