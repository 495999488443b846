"""Shape features of the real circuits beside those of the generalist's track generator.

    uv run python experiments/track_features.py [--out experiments/results/track_features.txt]

Per real circuit (every *_centerline.csv in <repo>/../shared/tracks/f1tenth_racetracks, loaded
as `track=csv` loads it) and over `features.samples` seeds of the generalist's track
(`experiments=generalist`: track=generator from seed `features.first_seed`): length, road width
(min / median / max), tightest radius of curvature, longest straight (f1exp.tracks.features;
the smoothing and the straight threshold are `features.*` in experiments/generalist.yaml). Then
the envelope (min, median, max over circuits or seeds) of each. Numbers only: no track data.
Not a test.
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path

from hydra.utils import instantiate

from f1exp.config import REPO_ROOT, compose, group_option
from f1exp.tracks.features import FEATURES, measure

SHARED = REPO_ROOT.parent / "shared" / "tracks" / "f1tenth_racetracks"


def real_features(settings) -> dict[str, dict[str, float]]:
    """Features of every real circuit by name ({} when ../shared is absent)."""
    out = {}
    for path in sorted(SHARED.glob("*_centerline.csv")):
        track = instantiate(group_option("track", "csv", f"track.path={path}"))
        out[track.name] = measure(track, settings.smoothing, settings.straight_curvature).as_dict()
    return out


def generator_features(cfg) -> dict[str, dict[str, float]]:
    """Features of cfg.features.samples generated tracks, by seed."""
    s = cfg.features
    track_cfg = compose(["experiments=generalist"]).track
    out = {}
    for seed in range(int(s.first_seed), int(s.first_seed) + int(s.samples)):
        track = instantiate(track_cfg, seed=seed)
        out[str(seed)] = measure(track, s.smoothing, s.straight_curvature).as_dict()
    return out


def envelope(rows: dict[str, dict[str, float]]) -> dict[str, tuple[float, float, float]]:
    """(min, median, max) of each feature over the rows."""
    return {
        k: (min(v), statistics.median(v), max(v))
        for k in FEATURES
        for v in [[r[k] for r in rows.values()]]
    }


def table(rows: dict[str, dict[str, float]], title: str) -> list[str]:
    lines = [title, f"{'':16s}" + "".join(f"{k:>17s}" for k in FEATURES)]
    for name, r in rows.items():
        lines.append(f"{name:16s}" + "".join(f"{r[k]:17.2f}" for k in FEATURES))
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=None, help="also write the table here")
    args = parser.parse_args()
    cfg = compose(["experiments=generalist"])
    s = cfg.features
    lines = [
        f"features: centerline smoothed over {s.smoothing} m for curvature; a straight is "
        f"|curvature| < {s.straight_curvature} 1/m; widths are w_left + w_right of the Track",
        "",
    ]
    real = real_features(s)
    generated = generator_features(cfg)
    if real:
        lines += table(real, f"real circuits ({len(real)}, {SHARED.name}):") + [""]
    else:
        lines += [f"real circuits: {SHARED} absent, skipped", ""]
    lines.append(
        f"envelopes (min / median / max); generator: track=generator, seeds "
        f"{s.first_seed}..{int(s.first_seed) + int(s.samples) - 1}"
    )
    lines.append(f"{'feature':18s}{'real circuits':>28s}{'generator':>28s}")
    real_env = envelope(real) if real else {}
    gen_env = envelope(generated)
    for k in FEATURES:
        cells = ["{:8.2f} {:8.2f} {:8.2f}".format(*e[k]) if e else "-" for e in (real_env, gen_env)]
        lines.append(f"{k:18s}{cells[0]:>28s}{cells[1]:>28s}")
    text = "\n".join(lines)
    print(text)
    if args.out is not None:
        args.out.write_text(text + "\n")


if __name__ == "__main__":
    main()
