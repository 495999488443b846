"""Where f1exp-report writes without --out: never into a repository's root."""

import pytest

from f1exp.report import default_out


def test_one_folder_is_its_own_report_folder(tmp_path):
    assert default_out([tmp_path / "sweep"]) == tmp_path / "sweep"


def test_several_folders_report_into_the_folder_they_share(tmp_path):
    runs = [tmp_path / "runs" / "train" / name for name in ("a", "b/c")]
    for run in runs:
        run.mkdir(parents=True)
    assert default_out(runs) == (tmp_path / "runs" / "train").resolve()


def test_folders_sharing_only_a_checkout_root_need_out(tmp_path):
    (tmp_path / ".git").mkdir()
    runs = [tmp_path / "runs" / "a", tmp_path / "elsewhere" / "b"]
    with pytest.raises(ValueError, match="--out DIR"):
        default_out(runs)
