"""benchsuite.stats against rliable's own numbers: the same definitions, our (faster) resampling."""

import numpy as np
import pytest
from rliable import library as rly
from rliable import metrics as rly_metrics

from benchsuite import stats


@pytest.fixture
def scores():
    rng = np.random.default_rng(7)
    return rng.normal([0.2, 0.5, 0.9], 0.2, size=(10, 3))  # 10 runs x 3 tasks


def test_point_estimates_are_rliables(scores):
    columns = list(scores.T)
    assert stats.interval(columns, stats.iqm).point == pytest.approx(rly_metrics.aggregate_iqm(scores))
    assert stats.interval(columns, stats.mean).point == pytest.approx(rly_metrics.aggregate_mean(scores))
    assert stats.interval(columns, stats.median).point == pytest.approx(rly_metrics.aggregate_median(scores))


def test_stratified_bootstrap_intervals_match_rliables(scores):
    ours = stats.interval(list(scores.T), stats.iqm, reps=5000)
    _, theirs = rly.get_interval_estimates({"x": scores}, lambda m: np.array([rly_metrics.aggregate_iqm(m)]),
                                           reps=5000)
    low, high = theirs["x"][:, 0]
    assert ours.low == pytest.approx(low, abs=0.02) and ours.high == pytest.approx(high, abs=0.02)
    assert ours.low < ours.point < ours.high


def test_probability_of_improvement_is_rliables(scores):
    other = scores + np.random.default_rng(8).normal(0.1, 0.2, scores.shape)
    ours = stats.probability_of_improvement(list(other.T), list(scores.T), reps=500)
    assert ours.point == pytest.approx(rly_metrics.probability_of_improvement(other, scores))
    assert ours.low <= ours.point <= ours.high
    assert stats.probability_of_improvement([[1.0, 1.0]], [[1.0, 1.0]]).point == 0.5  # ties count half


def test_intervals_are_deterministic_and_strata_may_differ_in_size():
    groups = [[1.0, 2.0, 3.0], [10.0, 20.0]]
    assert stats.interval(groups) == stats.interval(groups)
    one = stats.interval([[5.0]])
    assert (one.point, one.low, one.high) == (5.0, 5.0, 5.0)
    with pytest.raises(ValueError, match="at least one score"):
        stats.interval([[1.0], []])


def test_normalization_runs_from_random_to_reference_in_either_direction():
    assert stats.normalize(150.0, 100.0, 200.0) == pytest.approx(0.5)
    assert stats.normalize(30.0, 35.0, 29.0) == pytest.approx(5 / 6)  # lower is better: 35 random, 29 expert
    with pytest.raises(ValueError, match="two different references"):
        stats.normalize(1.0, 2.0, 2.0)


def test_sample_efficiency_area_and_steps_to_threshold():
    assert stats.area_under_curve([0, 50, 100], [0.0, 1.0, 1.0]) == pytest.approx(0.75)
    assert stats.steps_to_threshold([10, 20, 30], [0.1, 0.6, 0.9], 0.5) == 20
    assert stats.steps_to_threshold([10, 20], [40.0, 38.0], 30.0, higher_is_better=False) is None  # not reached


def test_difference_of_two_samples_has_a_bootstrap_interval():
    gap = stats.difference([10.0, 12.0, 14.0], [1.0, 2.0, 3.0])
    assert gap.point == pytest.approx(10.0) and gap.low < 10.0 < gap.high
    assert stats.difference([5.0], [5.0]) == stats.Interval(0.0, 0.0, 0.0)


def test_seeds_needed_scale_the_interval_of_a_difference_as_one_over_root_seeds():
    from benchsuite.stats import Interval, seeds_needed

    assert seeds_needed(Interval(1.0, 0.2, 1.8), 5) == 5  # excludes 0 already
    assert seeds_needed(Interval(-1.0, -1.5, -0.5), 3) == 3
    assert seeds_needed(Interval(1.0, -1.0, 3.0), 5) == 20  # half-width 2 -> 1 needs 4x the seeds
    assert seeds_needed(Interval(0.1, -0.9, 1.1), 4) == 400
    assert seeds_needed(Interval(0.0, -1.0, 1.0), 5) is None
    assert seeds_needed(Interval(1.0, -0.01, 2.01), 5) == 6  # just short: at least one more
