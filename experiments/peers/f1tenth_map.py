"""A track's walls as an f1tenth_gym map: an occupancy image (PGM) and its YAML.

f1tenth_gym (ScanSimulator2D.set_map) flips the image top to bottom, so that row 0 is the row
at the map's origin, counts pixels <= 128 as occupied and casts its LiDAR by sphere tracing on
the distance transform of the free pixels, stopping in the first occupied one. Here the road,
the pixels whose centre lies between the two walls, is free and everything else is occupied:
a ray stops in the first pixel past the wall face, so it reads up to about one pixel long.
Pure numpy (no f1exp import): bench_sim.py passes the walls in.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def occupancy(walls: list[np.ndarray], resolution: float, margin: float = 1.0):
    """(image, origin): a uint8 image, row 0 at the lowest y, 255 where a pixel's centre is
    inside an odd number of the closed wall loops (between a track's two walls) and 0 elsewhere,
    and the (x, y) of its lower-left corner; `margin` metres of occupied border around it."""
    points = np.vstack(walls)
    lo = points.min(axis=0) - margin
    width, height = np.ceil((points.max(axis=0) + margin - lo) / resolution).astype(int)
    a = np.vstack(walls)  # edges a -> b of every closed loop
    b = np.vstack([np.roll(w, -1, axis=0) for w in walls])
    xs = lo[0] + (np.arange(width) + 0.5) * resolution
    image = np.zeros((height, width), np.uint8)
    for row in range(height):  # scanline fill, even-odd rule
        y = lo[1] + (row + 0.5) * resolution
        hit = (a[:, 1] > y) != (b[:, 1] > y)
        t = (y - a[hit, 1]) / (b[hit, 1] - a[hit, 1])
        crossings = np.sort(a[hit, 0] + t * (b[hit, 0] - a[hit, 0]))
        image[row, np.searchsorted(crossings, xs) % 2 == 1] = 255
    return image, (float(lo[0]), float(lo[1]))


def write_map(stem: Path, image: np.ndarray, origin: tuple[float, float], resolution: float):
    """stem.pgm (binary PGM, top row first as map images are stored) and stem.yaml, the
    map_server fields f1tenth_gym reads (it uses resolution and origin)."""
    height, width = image.shape
    header = b"P5\n%d %d\n255\n" % (width, height)
    stem.with_suffix(".pgm").write_bytes(header + image[::-1].tobytes())
    stem.with_suffix(".yaml").write_text(
        f"image: {stem.name}.pgm\nresolution: {resolution}\n"
        f"origin: [{origin[0]}, {origin[1]}, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
