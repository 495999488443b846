"""track=generator: its circuits honour the configured ranges, and their features cover those
of the real circuits (the test set; measured only, never trained on)."""

import numpy as np
import pytest
from hydra.utils import instantiate
from omegaconf import OmegaConf

from f1exp.config import compose, group_option
from f1exp.tracks import TrackError, geometry, random_circuit
from f1exp.tracks.features import FEATURES, longest_run, measure

from .conftest import SHARED

SEEDS = range(24)


@pytest.fixture(scope="module")
def generalist():
    return compose(["experiments=generalist"])


@pytest.fixture(scope="module")
def generated(generalist):
    s = generalist.features
    tracks = {seed: instantiate(generalist.track, seed=seed) for seed in SEEDS}
    feats = {seed: measure(t, s.smoothing, s.straight_curvature) for seed, t in tracks.items()}
    return tracks, feats


def test_generated_circuits_lie_in_the_configured_ranges(generated, generalist):
    c = generalist.track
    tracks, feats = generated
    for seed, f in feats.items():
        assert c.length[0] - c.spacing <= f.length <= c.length[1] + c.spacing, seed
        # one width per circuit; walls trimmed at a hairpin may only narrow it
        assert c.width[0] - 1e-9 <= f.width_median <= c.width[1] + 1e-9, seed
        assert f.width_max == pytest.approx(f.width_median) and f.width_min > 2 * c.min_half_width
        # curvature measured on a further-smoothed line: never tighter than the generator allows
        assert f.min_radius >= c.min_radius, seed
        assert f.longest_straight >= c.main_straight[0] - 2 * c.transition, seed
    # the draws spread over the ranges, not around one value
    lengths = [f.length for f in feats.values()]
    assert np.ptp(lengths) > 0.6 * (c.length[1] - c.length[0])
    assert np.ptp([f.width_median for f in feats.values()]) > 0.6 * (c.width[1] - c.width[0])
    clockwise = [geometry.signed_area(t.centerline) < 0 for t in tracks.values()]
    assert 0 < sum(clockwise) < len(clockwise)  # mirrored ones run the other way round


def test_a_seed_always_gives_the_same_circuit(generalist, generated):
    again = instantiate(generalist.track, seed=SEEDS[3])
    np.testing.assert_array_equal(again.centerline, generated[0][SEEDS[3]].centerline)
    assert not np.array_equal(generated[0][0].centerline[:5], generated[0][1].centerline[:5])


def test_bad_ranges_name_their_key():
    kwargs = OmegaConf.to_container(group_option("track", "generator"))
    kwargs.pop("_target_")
    with pytest.raises(TrackError, match=r"track.hairpin_radius .* got \[2.0, 1.0\]"):
        random_circuit(**{**kwargs, "hairpin_radius": [2.0, 1.0]})
    with pytest.raises(TrackError, match="track.length must be"):
        random_circuit(**{**kwargs, "length": 300.0})


def test_longest_run_wraps_across_the_start():
    mask = np.array([True, True, False, True, False, True, True])
    assert longest_run(mask, np.ones(7)) == 4.0
    assert longest_run(np.ones(3, bool), np.full(3, 2.0)) == 6.0


@pytest.mark.skipif(not SHARED.is_dir(), reason=f"{SHARED} absent: the real circuits are needed")
def test_the_generator_covers_the_real_circuits_features(generated, generalist):
    s = generalist.features
    real, csv = {}, group_option("track", "csv")
    for path in sorted(SHARED.glob("*_centerline.csv")):
        track = instantiate(OmegaConf.merge(csv, {"path": str(path)}))
        real[track.name] = measure(track, s.smoothing, s.straight_curvature).as_dict()
    assert len(real) == 23
    sample = [f.as_dict() for f in generated[1].values()]
    uncovered = {k: list(v) for k, v in s.uncovered.items()}
    for feature in FEATURES:
        low = min(f[feature] for f in sample)
        high = max(f[feature] for f in sample)
        margin = s.coverage_margin * (high - low)  # what a sample of len(SEEDS) may miss
        low, high = low - margin, high + margin
        outside = sorted(n for n, f in real.items() if not low <= f[feature] <= high)
        assert outside == sorted(uncovered.get(feature, [])), (feature, low, high)
