"""`uv run python -m f1exp.tracks.list_circuits [key=value ...]`: the circuits of the configured
folder (conf/track/circuit.yaml: $F1EXP_TRACKS or track.folder) as a Markdown table of their
lengths and raceline lap times."""

from __future__ import annotations

import sys

from f1exp.tracks.circuits import circuit_names, circuit_table
from f1exp.tracks.errors import TrackError


def main(argv: list[str] | None = None) -> None:
    """Print the circuits of the configured folder as a Markdown table (overrides: key=value)."""
    from hydra.utils import instantiate

    from f1exp.config import compose

    overrides = list(sys.argv[1:] if argv is None else argv)
    cfg = compose(["track=circuit", "track.name=_", *overrides]).track
    try:
        names = circuit_names(cfg.folder)
    except TrackError as err:
        sys.exit(f"error: {err}")
    if not names:
        sys.exit(f"error: no *_centerline.csv files in {cfg.folder}")
    tracks = []
    for name in names:
        cfg.name = name
        tracks.append(instantiate(cfg))
    print(circuit_table(tracks))


if __name__ == "__main__":
    main()
