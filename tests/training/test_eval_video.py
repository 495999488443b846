"""trainer.eval.video: periodic evaluation hands TensorBoard a GIF of its best episode, written
as an image summary (what add_video writes, without moviepy)."""

import imageio.v3 as iio

from f1exp.agents.build import build_policy
from f1exp.config import compose
from f1exp.training import periodic_eval
from f1exp.training.periodic_eval import PeriodicEvaluator
from f1exp.training.tensorboard import TensorBoardLogger

# 2 s at 25 Hz: 50 steps -> video frames 0..50 (25 fps), every 2nd in the GIF (10 fps -> 2)
SHORT = ["track=oval", "sim=single_track", "eval.time_limit=2.0", "trainer.eval.video=true"]


class Recorder:
    def __init__(self):
        self.gifs = {}

    def scalar(self, tag, value, step):
        pass

    def image(self, tag, image, step):
        pass

    def gif(self, tag, gif, step):
        self.gifs[tag] = gif


def test_periodic_evaluation_logs_a_gif_of_its_best_episode(tmp_path, monkeypatch):
    cfg = compose(SHORT)
    ftg = compose([*SHORT, "agent=ftg"])
    env = periodic_eval.build_env(cfg)

    class Learner:  # the learner's place taken by a baseline driver: the recording is tested
        def policy(self):
            return build_policy(ftg, env.observation_space)

    evaluator = PeriodicEvaluator(cfg, Learner(), tmp_path)
    logger = Recorder()
    evaluator(0, logger)
    frames = iio.imread(logger.gifs["eval/video"], index=None, extension=".gif")
    assert frames.shape[:3] == (26, 240, 320)  # half of 640 x 480
    assert next(iter(evaluator.envs.values())).gifs == []  # taken: none kept for the next round


def test_tensorboard_keeps_the_gif_bytes(tmp_path):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    gif = _tiny_gif()
    logger = TensorBoardLogger(tmp_path, total_steps=1, dir="tb", flush_secs=1)
    logger.gif("eval/video", gif, 7)
    logger.close()
    events = EventAccumulator(str(tmp_path / "tb"))
    events.Reload()
    (image,) = events.Images("eval/video")
    assert image.step == 7 and image.encoded_image_string == gif
    assert (image.width, image.height) == (4, 3)


def _tiny_gif() -> bytes:
    import numpy as np

    frames = np.zeros((2, 3, 4, 3), np.uint8)
    frames[1] = 255
    return iio.imwrite("<bytes>", frames, extension=".gif")
