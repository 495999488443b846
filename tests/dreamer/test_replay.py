import numpy as np
import pytest
import torch

from f1exp.dreamer.replay import LIDAR_LEVELS, Ratio, Replay


def fill(replay: Replay, steps: int, episode: int, space) -> None:
    """Stream e counts t = 0, 1, ... in `speed`; episodes of `episode` steps per stream."""
    n = replay.num_envs
    for t in range(steps):
        step = {k: np.zeros((n, *s.shape), np.float32) for k, s in space.spaces.items()}
        step["speed"][:, 0] = t + 1000 * np.arange(n)
        step["lidar"][:] = (t % 11) / 10
        step["action"] = np.zeros((n, 2), np.float32)
        step["reward"] = np.full(n, float(t), np.float32)
        step["is_first"] = np.full(n, t % episode == 0)
        step["is_terminal"] = np.full(n, t % episode == episode - 1)
        replay.add(step)


def test_bytes_per_step_and_storage_are_compact(helpers):
    space = helpers.obs_space(108)
    replay = Replay(space, 2, num_envs=4, capacity=4000, batch=2, length=8)
    # lidar 108 x uint16, speed + steering + prev_action 4 x f32, action 2 x f32, reward f32,
    # is_first + is_terminal bool: 216 + 16 + 8 + 4 + 2 = 246 bytes.
    assert replay.bytes_per_step == 246
    assert sum(v.nbytes for v in replay.data.values()) == 4000 * 246
    assert replay.data["lidar"].dtype == np.uint16


def test_samples_are_consecutive_and_flags_follow_episodes(helpers):
    space = helpers.obs_space(12)
    replay = Replay(space, 2, num_envs=3, capacity=3 * 200, batch=32, length=16, seed=0)
    fill(replay, 150, episode=7, space=space)
    batch = replay.sample_arrays(32, 16)
    t = batch["speed"][..., 0] % 1000
    assert np.all(np.diff(t, axis=1) == 1)  # one stream, consecutive steps
    assert np.array_equal(batch["is_first"], t % 7 == 0)
    assert np.array_equal(batch["is_terminal"], t % 7 == 6)
    assert np.array_equal(batch["reward"], t)
    assert batch["is_first"][:, 1:].any()  # sequences do cross episode boundaries
    streams = np.unique(batch["speed"][..., 0] // 1000)
    assert set(streams) <= {0, 1, 2} and len(streams) > 1
    torch_batch = replay.sample("cpu")
    assert (
        torch_batch["lidar"].shape == (32, 16, 12) and torch_batch["lidar"].dtype == torch.float32
    )


def test_lidar_quantisation_error_and_range_check(helpers):
    space = helpers.obs_space(108)
    replay = Replay(space, 2, num_envs=1, capacity=64, batch=1, length=4)
    lidar = np.random.default_rng(0).random((1, 108)).astype(np.float32)
    for _ in range(4):
        replay.add(
            {
                "lidar": lidar,
                "speed": np.zeros((1, 1)),
                "steering": np.zeros((1, 1)),
                "prev_action": np.zeros((1, 2)),
                "action": np.zeros((1, 2)),
                "reward": np.zeros(1),
                "is_first": np.ones(1, bool),
                "is_terminal": np.zeros(1, bool),
            }
        )
    out = replay.sample_arrays(1, 4)["lidar"]
    assert np.abs(out - lidar[None]).max() <= 0.5 / LIDAR_LEVELS + 1e-7
    bad = lidar.copy()
    bad[0, 3] = 1.5
    with pytest.raises(ValueError, match="lidar"):
        replay.add(
            {
                "lidar": bad,
                "speed": np.zeros((1, 1)),
                "steering": np.zeros((1, 1)),
                "prev_action": np.zeros((1, 2)),
                "action": np.zeros((1, 2)),
                "reward": np.zeros(1),
                "is_first": np.ones(1, bool),
                "is_terminal": np.zeros(1, bool),
            }
        )


def test_ring_buffer_keeps_the_newest_steps_and_round_trips(helpers):
    space = helpers.obs_space(12)
    replay = Replay(space, 2, num_envs=2, capacity=2 * 50, batch=64, length=10, seed=3)
    fill(replay, 130, episode=9, space=space)
    assert len(replay) == 100
    t = replay.sample_arrays(64, 10)["speed"][..., 0] % 1000
    assert t.min() >= 80 and t.max() <= 129 and np.all(np.diff(t, axis=1) == 1)
    copy = Replay(space, 2, num_envs=2, capacity=2 * 50, batch=64, length=10)
    copy.load_state_dict(replay.state_dict())
    a, b = replay.sample_arrays(8, 10), copy.sample_arrays(8, 10)
    assert all(np.array_equal(a[k], b[k]) for k in a)


def test_sampling_needs_a_full_sequence(helpers):
    space = helpers.obs_space(12)
    replay = Replay(space, 2, num_envs=1, capacity=100, batch=2, length=10)
    fill(replay, 5, episode=100, space=space)
    with pytest.raises(ValueError, match="fewer than the sequence length"):
        replay.sample()


def test_ratio_gives_train_ratio_over_batch_steps_updates_with_carry():
    ratio = Ratio(train_ratio=32, batch_steps=16 * 64)  # one update every 32 env steps
    assert ratio(1000) == 1  # the reference trains once right away
    done = 0
    for step in range(1000 + 10, 1000 + 10 * 65, 10):
        done += ratio(step)
    assert done == (640 // 32)  # 640 env steps -> 20 updates, fractions carried
    restored = Ratio(32, 1024)
    restored.load_state_dict(ratio.state_dict())
    assert restored(1000 + 640 + 32) == ratio(1000 + 640 + 32) == 1
    assert Ratio(0, 1024)(5) == 0
