"""Circuits by name: resolution in a folder (default, F1EXP_TRACKS, track.folder), the errors
that list the names found, the raceline loaded beside the centerline, the listing command."""

from __future__ import annotations

import numpy as np
import pytest
from hydra.utils import instantiate

from f1exp.config import REPO_ROOT, compose
from f1exp.tracks import TrackError
from f1exp.tracks.circuits import circuit_names, circuit_path

R = 10.0  # m, radius of the synthetic circuits


def circle_files(folder, name, raceline=True, speed=4.0, points=120):
    folder.mkdir(parents=True, exist_ok=True)
    u = np.linspace(0, 2 * np.pi, points, endpoint=False)
    x, y = R * np.cos(u), R * np.sin(u)
    rows = [f"{a:.6f}, {b:.6f}, 1.1, 1.1" for a, b in zip(x, y, strict=True)]
    (folder / f"{name}_centerline.csv").write_text(
        "# x_m, y_m, w_tr_right_m, w_tr_left_m\n" + "\n".join(rows)
    )
    if raceline:
        r = R - 0.3  # inside the centerline, on the road
        line = [f"0; {r * np.cos(a):.6f}; {r * np.sin(a):.6f}; 0; 0; {speed}; 0" for a in u]
        header = "# a\n# b\n# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2\n"
        (folder / f"{name}_raceline.csv").write_text(header + "\n".join(line))


def circuit(folder, name):
    return instantiate(
        compose(["track=circuit", f"track.name={name}", f"track.folder={folder}"]).track
    )


def test_circuit_by_name_loads_its_raceline(tmp_path):
    circle_files(tmp_path, "Ring")
    circle_files(tmp_path, "Plain", raceline=False)
    assert circuit_names(tmp_path) == ["Plain", "Ring"]
    ring = circuit(tmp_path, "Ring")
    assert ring.name == "Ring" and ring.length == pytest.approx(2 * np.pi * R, rel=0.01)
    # 120 chords of radius 9.7 at 4 m/s.
    chord = 2 * (R - 0.3) * np.sin(np.pi / 120)
    assert ring.raceline.lap_time == pytest.approx(120 * chord / 4.0, rel=1e-6)
    assert circuit(tmp_path, "Plain").raceline is None
    assert circuit(tmp_path, "ring").name == "Ring"  # case is forgiven when one name matches
    no_line = compose(
        ["track=circuit", "track.name=Ring", f"track.folder={tmp_path}", "track.raceline=false"]
    )
    assert instantiate(no_line.track).raceline is None


def test_unknown_name_lists_the_circuits_found(tmp_path):
    circle_files(tmp_path, "Ring")
    circle_files(tmp_path, "Oval")
    with pytest.raises(TrackError, match="no circuit named 'Rnig'.*the circuits found: Oval, Ring"):
        circuit_path("Rnig", tmp_path)


def test_missing_folder_says_which_path_and_how_to_set_it(tmp_path):
    missing = tmp_path / "nowhere"
    with pytest.raises(TrackError) as err:
        circuit_path("Ring", missing)
    assert str(missing) in str(err.value)
    assert "F1EXP_TRACKS" in str(err.value) and "track.folder" in str(err.value)


def test_folder_default_environment_variable_and_key(tmp_path, monkeypatch):
    monkeypatch.delenv("F1EXP_TRACKS", raising=False)
    default = compose(["track=circuit", "track.name=X"]).track.folder
    assert default == f"{REPO_ROOT}/../shared/tracks/f1tenth_racetracks"
    monkeypatch.setenv("F1EXP_TRACKS", str(tmp_path))
    assert compose(["track=circuit", "track.name=X"]).track.folder == str(tmp_path)
    other = tmp_path / "other"
    assert compose(["track=circuit", "track.name=X", f"track.folder={other}"]).track.folder == str(
        other
    )
    circle_files(tmp_path, "Ring")
    assert instantiate(compose(["track=circuit", "track.name=Ring"]).track).name == "Ring"


def test_a_path_other_than_the_named_circuit_is_refused(tmp_path):
    circle_files(tmp_path, "Ring")
    circle_files(tmp_path, "Oval")
    cfg = compose(["track=circuit", "track.name=Ring", f"track.folder={tmp_path}"]).track
    cfg.path = str(tmp_path / "Oval_centerline.csv")
    with pytest.raises(Exception, match="track=csv"):
        instantiate(cfg)


def test_listing_command(tmp_path, capsys):
    from f1exp.tracks.list_circuits import main

    circle_files(tmp_path, "Ring")
    circle_files(tmp_path, "Plain", raceline=False)
    main([f"track.folder={tmp_path}"])
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("| circuit | length (m)")
    length = circuit(tmp_path, "Ring").length
    assert out[2] == f"| Plain | {length:.0f} | - | - |"
    assert out[3] == f"| Ring | {length:.0f} | 61 | 15.2 |"  # 120 chords of 9.7 m at 4 m/s
    with pytest.raises(SystemExit, match="does not exist"):
        main([f"track.folder={tmp_path / 'nowhere'}"])
