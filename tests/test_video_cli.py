"""f1exp-eval eval.video=true in a real subprocess: an MP4 and a GIF of the episode in the run
folder, a frame per control step at the default 25 fps."""

import json
import subprocess
import sys

import imageio.v2 as imageio
import imageio.v3 as iio
import pytest


@pytest.mark.integration
def test_evaluation_writes_a_video_of_its_episode(tmp_path):
    run_dir = tmp_path / "eval"
    cmd = [sys.executable, "-m", "f1exp.evaluate", "agent=pure_pursuit", "track=oval",
           "sim=single_track", "eval.episodes=1", "eval.laps=1", "eval.render_png=false",
           "eval.video=true", f"hydra.run.dir={run_dir}"]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    (episode,) = json.loads((run_dir / "results.json").read_text())["episodes"]
    assert episode["laps"] == 1
    with imageio.get_reader(run_dir / "oval_0.mp4", format="FFMPEG") as reader:
        count = sum(1 for _ in reader.iter_data())
        assert reader.get_meta_data()["size"] == (640, 480)
    assert count == episode["steps"] + 1  # the reset's frame and one per step (25 Hz, 25 fps)
    gif = iio.imread(run_dir / "oval_0.gif", index=None)
    assert gif.shape[1:3] == (240, 320)
    # every 2nd video frame (gif_fps 10 -> 12.5 fps), for gif_max_seconds 30 s at most
    assert len(gif) == min(episode["steps"] // 2 + 1, int(30 * 12.5) + 1)
