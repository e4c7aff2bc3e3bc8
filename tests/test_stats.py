"""agents.stats: the interquartile mean, bootstrap intervals and the probability of improvement, by hand."""

import numpy as np
import pytest

from agents import stats


def test_iqm_drops_the_lowest_and_highest_quarter():
    assert stats.iqm(np.array([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 100.0])) == pytest.approx(3.5)  # mean of 2, 3, 4, 5
    assert stats.iqm(np.array([7.0])) == 7.0


def test_probability_of_improvement_counts_pairs_and_half_ties():
    assert stats.probability_of_improvement(np.array([2.0, 3.0]), np.array([1.0, 2.0])) == pytest.approx(3.5 / 4)
    assert stats.probability_of_improvement(np.array([1.0]), np.array([1.0])) == 0.5
    assert stats.probability_of_improvement(np.array([0.0]), np.array([1.0, 2.0])) == 0.0


def test_bootstrap_interval_holds_the_point_and_narrows_with_more_episodes():
    rng = np.random.default_rng(1)
    few = [rng.normal(0.5, 0.1, 10) for _ in range(3)]
    many = [rng.normal(0.5, 0.1, 1000) for _ in range(3)]
    point, low, high = stats.bootstrap_ci(few)
    assert low <= point <= high
    _, low_many, high_many = stats.bootstrap_ci(many)
    assert high_many - low_many < (high - low) / 3
    assert stats.bootstrap_ci(few) == stats.bootstrap_ci(few)  # fixed seed: reproducible tables


def test_the_interval_sees_seed_to_seed_variation():
    """Three runs, each tight but far apart: an interval over episodes alone would be narrow."""
    runs = [np.full(100, 0.2), np.full(100, 0.5), np.full(100, 0.8)]
    _, low, high = stats.bootstrap_ci(runs)
    assert low <= 0.3 and high >= 0.7


def test_improvement_interval_says_beats_only_when_clear():
    better = [np.full(50, 0.9) + 0.01 * np.arange(50) / 50]
    worse = [np.full(50, 0.5)]
    point, low, high = stats.improvement_ci(better, worse)
    assert point == 1.0 and low > 0.5
    same = [np.linspace(0, 1, 50)]
    _, low, high = stats.improvement_ci(same, [np.linspace(0, 1, 50)])
    assert low < 0.5 < high


def test_iqm_matches_rliable_when_it_is_installed():
    metrics = pytest.importorskip("rliable.metrics", reason="rliable is not installed (an optional cross-check)")
    scores = np.random.default_rng(0).uniform(size=(12, 1))
    assert stats.iqm(scores) == pytest.approx(metrics.aggregate_iqm(scores))


def test_a_rate_whose_resamples_can_have_no_denominator_gets_an_unbounded_interval_not_nan():
    """A run with no crossing (a car that never moves) drawn alone gives an infinite rate in that replicate: the
    interval's upper bound is then inf, not nan (which printed a row without an interval)."""
    standstill = [np.zeros((100, 2))]
    careful = [np.array([[1.0, 1.0]] * 7 + [[0.0, 1.0]] * 93)]
    point, low, high = stats.bootstrap_ci([standstill, careful], lambda p: 1000 * stats.ratio(p))
    assert point == pytest.approx(70.0) and np.isfinite(low) and high == float("inf")


def test_a_difference_of_rates_leaves_out_the_draws_where_it_is_undefined():
    standstill = [np.zeros((100, 2))]
    careful = [np.array([[1.0, 1.0]] * 7 + [[0.0, 1.0]] * 93)]
    honest = [np.array([[1.0, 1.0]] * 1 + [[0.0, 1.0]] * 99)]
    point, low, high = stats.difference_ci([standstill, careful], [honest, careful], statistic=lambda p: 1000 * stats.ratio(p))
    assert not np.isnan(low) and not np.isnan(high) and low <= point <= high
