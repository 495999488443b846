"""Evaluation videos: the MP4 and the GIF decode to the frames the stride says, at the configured
sizes; the text is drawn where it goes; render() gives the video's frame."""

import imageio.v2 as imageio
import imageio.v3 as iio
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hydra.utils import instantiate

import f1exp
from f1exp.config import compose, group_option
from f1exp.evaluation.harness import run_episodes
from f1exp.evaluation.video import EpisodeVideos, VideoSettings
from f1exp.sim import render
from f1exp.sim.frames import FrameDrawer, FrameStyle, lap_lines

# 2 s at 25 Hz = 50 control steps; no collision ends it early (a straight, slow drive)
SHORT = ("track=oval", "sim=single_track", "env.time_limit=2.0", "env.terminate_on_collision=false")
SLOW_STRAIGHT = np.array([0.0, -1.0], np.float32)


def drive(env, steps_max=1000):
    env.reset(seed=0)
    for step in range(1, steps_max + 1):
        *_, terminated, truncated, _ = env.step(SLOW_STRAIGHT)
        if terminated or truncated:
            return step
    raise AssertionError("the episode did not end")


def test_mp4_and_gif_have_the_strides_frames_and_sizes(tmp_path):
    env = f1exp.make_env(*SHORT, "eval.video_width=320", "eval.video_height=240",
                         render_mode="rgb_array")  # fmt: skip
    # 5 fps at 25 Hz: a frame every 5 steps; GIF at 2.5 fps: every 2nd video frame; half size
    settings = VideoSettings(fps=5.0, gif_fps=2.5, gif_scale=0.5)
    videos = EpisodeVideos(env, settings, tmp_path)
    steps = drive(videos)
    videos.close()
    assert steps == 50
    mp4, gif = tmp_path / "oval_0.mp4", tmp_path / "oval_0.gif"
    assert videos.paths == [mp4, gif]
    with imageio.get_reader(mp4, format="FFMPEG") as reader:
        frames = list(reader.iter_data())  # (its len() is inf: ffmpeg does not say)
        assert reader.get_meta_data()["fps"] == pytest.approx(5.0)  # simulated real time
    assert len(frames) == 11  # steps 0, 5, ..., 50
    assert frames[0].shape == (240, 320, 3)
    gif_frames = iio.imread(gif, index=None)
    assert gif_frames.shape[:3] == (6, 120, 160)  # video frames 0, 2, ..., 10


def test_the_gif_stops_at_its_maximum_length(tmp_path):
    env = f1exp.make_env(*SHORT, render_mode="rgb_array")
    settings = VideoSettings(fps=25.0, gif_fps=5.0, gif_max_seconds=1.0)
    videos = EpisodeVideos(env, settings, None)  # nothing written: GIFs kept in memory
    drive(videos)
    drive(videos)
    videos.close()
    assert videos.paths == [] and len(videos.gifs) == 2
    frames = iio.imread(videos.gifs[0], index=None, extension=".gif")
    assert len(frames) == 6  # video frames 0, 5, ..., 25: the first 1.0 s at 5 fps


@pytest.fixture(scope="module")
def oval():
    return instantiate(group_option("track", "oval"))


FOOTPRINT = instantiate(group_option("vehicle", "f1tenth")).footprint


@pytest.mark.parametrize("view", ["follow", "track"])
def test_text_changes_the_pixels_where_it_goes(oval, view):
    drawer = FrameDrawer(FrameStyle(view=view, font_px=18))
    pose = oval.pose_at(5.0)
    plain = drawer.frame(oval, pose, FOOTPRINT, [tuple(pose[:2])])
    text = drawer.frame(oval, pose, FOOTPRINT, [tuple(pose[:2])],
                        lines=lap_lines(1, [21.37], 30.0, 3.4, laps=2))  # fmt: skip
    changed = np.any(plain != text, axis=2)
    rows, cols = np.nonzero(changed)
    assert changed[:18, :60].any()  # the first line, at the top left corner
    # three lines of 18 px and their padding, as wide as "last lap 21.37 s" at most
    assert rows.max() < 3 * 18 + 4 * 6 and cols.max() < 200
    assert lap_lines(1, [21.37], 30.0, 3.4, laps=2) == ["lap 2/2    8.6 s", "last lap 21.37 s",
                                                        " 3.4 m/s"]  # fmt: skip


def test_follow_view_keeps_the_car_in_the_middle(oval):
    drawer = FrameDrawer(FrameStyle(view="follow", width=320, height=240, window=10.0))
    scale = 320 / 10.0  # px per m
    for s in (5.0, 40.0):  # on a straight and in a bend
        pose = oval.pose_at(s)
        img = drawer.frame(oval, pose, FOOTPRINT, [])
        ahead = FOOTPRINT.center_offset * scale  # the body's centre, ahead of base_link
        col = round(160 + ahead * np.cos(pose[2]))
        row = round(120 - ahead * np.sin(pose[2]))  # image rows grow downwards
        assert tuple(img[row, col]) == render.CAR


def test_render_gives_the_configured_frame():
    env = f1exp.make_env(*SHORT, "eval.video_width=256", "eval.video_height=160",
                         "eval.video_view=track", render_mode="rgb_array")  # fmt: skip
    env.reset(seed=0)
    env.step(SLOW_STRAIGHT)
    img = env.render()
    assert img.shape == (160, 256, 3) and img.dtype == np.uint8
    assert env.metadata["render_fps"] == 25  # what gymnasium's RecordVideo plays at
    env.close()
    assert f1exp.make_env(*SHORT).render() is None  # render_mode None: no frames


@pytest.mark.filterwarnings("ignore:.*Box observation space")  # the unbounded speed, known
def test_gymnasiums_checker_passes_the_rgb_array_mode():
    """What gymnasium's RecordVideo relies on (it needs moviepy to write, f1exp doesn't ship it)."""
    env = f1exp.make_env(*SHORT, render_mode="rgb_array")
    check_env(env)  # its render checks included
    env.close()


@pytest.mark.parametrize(
    ("override", "key"),
    [("eval.video_view=side", "eval.video_view"), ("eval.video_width=641", "eval.video_width")],
)
def test_bad_frame_settings_name_their_key(override, key):
    with pytest.raises(ValueError, match=key):
        f1exp.make_env(*SHORT, override, render_mode="rgb_array")


def test_bad_video_settings_name_their_key():
    with pytest.raises(ValueError, match="eval.gif_scale"):
        VideoSettings(gif_scale=2.0)
    with pytest.raises(ValueError, match="eval.video_name"):
        VideoSettings(name="{circuit}")


def test_videos_need_one_env_in_this_process(tmp_path):
    cfg = compose([*SHORT, "eval.video=true", f"eval.video_dir={tmp_path}", "eval.num_envs=2"])
    with pytest.raises(ValueError, match="eval.num_envs=1"):
        run_episodes(cfg)
