"""Real circuits by name (`track=circuit track.name=Spielberg`) in a folder of f1tenth_racetracks
files: `<Name>_centerline.csv`, and `<Name>_raceline.csv` where the circuit has one.

`uv run python -m f1exp.tracks.list_circuits` lists the circuits found, with their lengths and the
lap time of their racelines (conf/track/circuit.yaml's folder and loader settings).
"""

from __future__ import annotations

from pathlib import Path

from f1exp.tracks.csv_loader import load_csv
from f1exp.tracks.errors import TrackError
from f1exp.tracks.track import Track

ENV_VAR = "F1EXP_TRACKS"  # the folder, when set (conf/track/circuit.yaml)
SUFFIX = "_centerline.csv"


def circuits_folder(folder: str | Path) -> Path:
    """The folder as an absolute path, or a TrackError saying how to point at another one."""
    from hydra.utils import to_absolute_path  # lazily: importing Hydra costs ~0.1 s

    path = Path(to_absolute_path(str(folder))).resolve()
    if not path.is_dir():
        raise TrackError(
            f"the circuits folder {path} does not exist: set {ENV_VAR}=FOLDER or "
            "track.folder=FOLDER (a folder of f1tenth_racetracks *_centerline.csv files)"
        )
    return path


def circuit_names(folder: str | Path) -> list[str]:
    """Names of the circuits in the folder, sorted."""
    return sorted(p.name.removesuffix(SUFFIX) for p in circuits_folder(folder).glob("*" + SUFFIX))


def circuit_path(name: str, folder: str | Path) -> Path:
    """The centerline file of circuit `name`; an unknown name is a TrackError listing the names.
    Names match exactly, or else ignoring case when that picks one circuit."""
    names = circuit_names(folder)
    match = [n for n in names if n == name] or [n for n in names if n.lower() == str(name).lower()]
    if len(match) != 1:
        raise TrackError(
            f"no circuit named {name!r} in {circuits_folder(folder)}; the circuits found: "
            + (", ".join(names) if names else f"none (no *{SUFFIX} files)")
        )
    return circuits_folder(folder) / f"{match[0]}{SUFFIX}"


def load_circuit(name: str, folder: str, path: str, **loader) -> Track:
    """The circuit `name` of `folder` through the CSV loader (conf/track/circuit.yaml).

    path: the file the config derives from folder and name; a different one is refused, since
    track=csv is the way to load an arbitrary file."""
    from hydra.utils import to_absolute_path

    found = circuit_path(name, folder)
    if Path(to_absolute_path(str(path))).resolve() not in (
        found,
        found.with_name(f"{name}{SUFFIX}"),
    ):
        raise TrackError(
            f"track.path={path} is derived from track.folder and track.name with track=circuit; "
            "use track=csv track.path=FILE for another file"
        )
    return load_csv(str(found), **loader)


def circuit_table(tracks: list[Track]) -> str:
    """A Markdown table of circuits: length, raceline length and the raceline's lap time."""
    rows = [
        "| circuit | length (m) | raceline length (m) | raceline lap time (s) |",
        "|---|---|---|---|",
    ]
    for t in tracks:
        line = t.raceline
        racing = (f"{line.length:.0f}", f"{line.lap_time:.1f}") if line else ("-", "-")
        rows.append(f"| {t.name} | {t.length:.0f} | {racing[0]} | {racing[1]} |")
    return "\n".join(rows)
