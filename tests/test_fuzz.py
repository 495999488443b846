"""Property-based fuzzing (hypothesis) of everything that reads outside input: the CSV track
loader, the env's step and reset, the scan preprocessing shared with the ROS node, and the ROS
node's decoding of LaserScan messages (tests/ros/test_driver_logic.py). The only failures
allowed are the documented errors.

Each property runs a few hundred cases in the default suite and 1,000 in the slow one:
    uv run pytest -m slow tests/test_fuzz.py
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import f1exp
from f1exp.config import compose
from f1exp.sensors.lidar import preprocess_scan
from f1exp.tracks import TrackError, load_csv

CASES = [200, pytest.param(1000, marks=pytest.mark.slow)]
ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True, width=64)
SMALL = st.floats(-30.0, 30.0, allow_nan=False)


def run(examples, strategy, check):
    """check(value) for `examples` draws of `strategy`."""
    settings(
        max_examples=examples,
        deadline=None,
        database=None,
        derandomize=True,  # the same cases on every run: CI cannot pass by luck
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )(given(strategy)(check))()


# ----- the CSV track loader -------------------------------------------------------------------

CELL = st.one_of(
    ANY_FLOAT.map(repr),
    st.integers(-3, 3).map(str),  # few distinct points: duplicates and crossings
    st.sampled_from(["", "nan", "inf", "-1e308", "1e308", "x", "1,2", " 0 "]),
)
ROW = st.lists(CELL, min_size=3, max_size=5).map(", ".join)
CSV_TEXT = st.one_of(
    st.lists(ROW, max_size=40).map(
        lambda rows: "# x_m, y_m, w_tr_right_m, w_tr_left_m\n" + "\n".join(rows)
    ),
    st.lists(
        st.tuples(SMALL, SMALL, st.floats(0.01, 3.0), st.floats(0.01, 3.0)), min_size=0, max_size=40
    ).map(lambda rows: "\n".join(",".join(repr(v) for v in r) for r in rows)),
    st.binary(max_size=400).map(lambda b: b.decode("latin-1")),
    # Noisy circles: of a track's size (mostly valid: the loader's path past its checks), and of
    # any size (degenerate or far too long).
    st.tuples(
        st.floats(3.0, 60.0),
        st.integers(10, 60),
        st.floats(0.0, 0.05),
        st.floats(0.3, 1.5),
        st.integers(0, 2**32 - 1),
    ).map(lambda c: circle_csv(*c)),
    st.tuples(
        st.floats(1e-3, 1e9),
        st.integers(3, 60),
        st.floats(0.0, 0.3),
        st.floats(1e-3, 1e3),
        st.integers(0, 2**32 - 1),
    ).map(lambda c: circle_csv(*c)),
)


def circle_csv(radius, n, noise, width, seed):
    rng = np.random.default_rng(seed)
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = radius * (1 + noise * rng.uniform(-1, 1, n))
    rows = np.column_stack([r * np.cos(a), r * np.sin(a), np.full(n, width), np.full(n, width)])
    return "\n".join(",".join(repr(float(v)) for v in row) for row in rows)


@pytest.mark.parametrize("examples", CASES)
def test_csv_loader_gives_a_track_or_a_track_error(tmp_path, examples):
    # The loader itself, called as Hydra would (Hydra wraps its errors in its own).
    settings_ = {k: v for k, v in compose(["track=csv", "track.path=x"]).track.items()}
    settings_.pop("_target_")
    path = tmp_path / "fuzz_centerline.csv"
    settings_["path"] = str(path)
    settings_["max_vertices"] = 2000  # 500 m at 0.25 m: bigger tracks are refused, and fast

    built = []

    def check(text):
        path.write_text(text, encoding="latin-1")
        try:
            track = load_csv(**settings_)
        except TrackError as err:
            assert str(path) in str(err)
            return
        built.append(track.name)
        assert track.length > 0 and np.isfinite(track.centerline).all()
        assert np.isfinite(track.left_wall).all() and np.isfinite(track.right_wall).all()

    run(examples, CSV_TEXT, check)
    assert built, "no case got past the checks: the strategy lost its valid tracks"


# ----- the env's step and reset ---------------------------------------------------------------

ACTION = st.one_of(
    st.tuples(ANY_FLOAT, ANY_FLOAT).map(lambda a: np.array(a, dtype=np.float64)),
    st.lists(ANY_FLOAT, max_size=4).map(np.array),
    st.lists(st.lists(ANY_FLOAT, min_size=1, max_size=2), min_size=1, max_size=2).map(
        lambda rows: (
            np.array(rows, dtype=object) if len({len(r) for r in rows}) > 1 else np.array(rows)
        )
    ),
)
OPTIONS = st.one_of(
    st.none(),
    st.dictionaries(
        st.sampled_from(["pose", "speed", "pos", "seed"]),
        st.one_of(ANY_FLOAT, st.lists(ANY_FLOAT, max_size=4), st.text(max_size=3)),
        max_size=3,
    ),
)


@pytest.fixture(scope="module")
def env():
    e = f1exp.make_env("track=oval", "sim=single_track", "env.time_limit=2.0")
    yield e
    e.close()


def finite_observation(obs) -> bool:
    return all(np.isfinite(v).all() for v in obs.values())


@pytest.mark.parametrize("examples", CASES)
def test_env_steps_stay_finite_or_refuse_the_shape(env, examples):
    env.reset(seed=0)

    def check(actions):
        for action in actions:
            try:
                obs, reward, terminated, truncated, info = env.step(action)
            except ValueError as err:
                assert "shape (2,)" in str(err)
                continue
            assert math.isfinite(reward) and finite_observation(obs)
            if terminated or truncated:
                env.reset()

    run(examples, st.lists(ACTION, min_size=1, max_size=5), check)


@pytest.mark.parametrize("examples", CASES)
def test_env_reset_options_are_taken_or_refused_by_name(env, examples):
    def check(options):
        try:
            obs, info = env.reset(options=options)
        except ValueError as err:
            assert "reset option" in str(err)
        else:
            assert finite_observation(obs)
        obs, reward, *_ = env.step(np.zeros(2, np.float32))  # usable either way
        assert math.isfinite(reward)

    run(examples, OPTIONS, check)


# ----- the scan preprocessing (env and ROS node) ----------------------------------------------

SCANS = st.tuples(
    st.integers(0, 1200),
    st.sampled_from([1, 2, 3, 10]),
    st.floats(0.1, 100.0),
    st.lists(ANY_FLOAT, min_size=1, max_size=16),
)


@pytest.mark.parametrize("examples", CASES)
def test_scan_preprocessing_is_finite_in_range_or_refuses_the_length(examples):
    def check(case):
        n, downsample, max_range, values = case
        ranges = np.resize(np.array(values), n)
        try:
            out = preprocess_scan(ranges, max_range, downsample)
        except ValueError as err:
            assert "downsample" in str(err) or "beams" in str(err)
            return
        assert out.shape == (n // downsample,) and out.dtype == np.float32
        assert np.isfinite(out).all() and (out >= 0).all() and (out <= 1).all()

    run(examples, SCANS, check)
