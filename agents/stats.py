"""Statistics that mean something with a few training seeds (rliable's estimators, in numpy).

Agarwal et al., "Deep RL at the Edge of the Statistical Precipice" (NeurIPS 2021), and their
library rliable, recommend for few runs: the **interquartile mean** (the mean of the middle
50% of the scores; robust to an outlier run, less noisy than the median), **stratified
bootstrap confidence intervals**, and the **probability of improvement** P(X > Y) of one
method over another with its interval. A Student t interval over 3 runs (the previous
``compare``) gave intervals like 0.26 +- 1.11 on a [0, 1] score.

Here a method's scores come in groups: one group per training seed (run), each holding
that run's per-episode scores, or (nested one level deeper) one group per run holding one
group per **test family** (a family is one traffic seed range; family-to-family differences
are larger than the episodes of one family suggest). The bootstrap is hierarchical ("over
runs, then families, then episodes"): each replicate draws runs with replacement, then
families within each drawn run, then episodes within each drawn family, so the seed-to-seed,
family-to-family and episode-to-episode variation all reach the interval. With one run and
one family it reduces to the bootstrap over episodes. The probability of
improvement compares episodes: P(a random episode of X scores higher than a random episode
of Y), ties counting one half (the Mann-Whitney U statistic over n x m pairs, as rliable's
``probability_of_improvement`` computes it over runs). Every interval is a 95% percentile
interval of :data:`REPLICATES` replicates with a fixed seed, so a table is reproducible.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

REPLICATES = 2000
LEVEL = 0.95
SEED = 0

#: Scores in groups: a list of per-episode arrays (runs), or of such lists (runs of families), nested freely.
Groups = Sequence[Any]


def iqm(values: np.ndarray) -> float:
    """Interquartile mean: the mean after dropping the lowest and highest 25% (``scipy.stats.trim_mean(x, 0.25)``)."""
    x = np.sort(np.asarray(values, dtype=float).ravel())
    cut = int(0.25 * len(x))
    return float(np.mean(x[cut : len(x) - cut])) if len(x) else float("nan")


def mean(values: np.ndarray) -> float:
    return float(np.mean(values))


def _clean(groups: Any) -> Any:
    """Leaves as float arrays, empty groups dropped (a group of empty groups too)."""
    if isinstance(groups, np.ndarray) or (len(groups) and not isinstance(groups[0], list | tuple | np.ndarray)):
        return np.asarray(groups, dtype=float)
    out = [_clean(g) for g in groups]
    return [g for g in out if len(g)]


def _flatten(groups: Any) -> np.ndarray:
    if isinstance(groups, np.ndarray):
        return groups
    return np.concatenate([_flatten(g) for g in groups])


def _resample(groups: Any, rng: np.random.Generator) -> np.ndarray:
    """One hierarchical bootstrap replicate: groups with replacement at each level, then episodes within each."""
    if isinstance(groups, np.ndarray):
        return groups[rng.integers(len(groups), size=len(groups))]
    picks = rng.integers(len(groups), size=len(groups))
    return np.concatenate([_resample(groups[i], rng) for i in picks])


def bootstrap_ci(
    groups: Groups, statistic: Callable[[np.ndarray], float] = mean, replicates: int = REPLICATES, seed: int = SEED
) -> tuple[float, float, float]:
    """(statistic of all scores pooled, lower and upper 95% bound) by the hierarchical bootstrap."""
    groups = _clean(list(groups))
    if isinstance(groups, np.ndarray):
        groups = [groups]
    if not len(groups):
        return float("nan"), float("nan"), float("nan")
    rng = np.random.default_rng(seed)
    point = statistic(_flatten(groups))
    draws = np.array([statistic(_resample(groups, rng)) for _ in range(replicates)])
    low, high = _interval(draws)
    return point, low, high


def _interval(draws: np.ndarray) -> tuple[float, float]:
    """The 95% percentile interval of bootstrap draws. A rate with no denominator is inf in a draw (a run with no
    crossing drawn alone), a difference of two such rates nan: the quantiles are then read without interpolating
    (inf - inf is no number), the nan draws left out (a difference that is undefined in a draw says nothing about its
    sign; with none left the bounds are nan), so that such a bound says inf instead of nan."""
    if np.isfinite(draws).all():
        low, high = np.quantile(draws, [(1 - LEVEL) / 2, (1 + LEVEL) / 2])
        return float(low), float(high)
    draws = draws[~np.isnan(draws)]
    if not len(draws):
        return float("nan"), float("nan")
    low, high = np.quantile(draws, [(1 - LEVEL) / 2, (1 + LEVEL) / 2], method="inverted_cdf")
    return float(low), float(high)


def probability_of_improvement(x: np.ndarray, y: np.ndarray) -> float:
    """P(X > Y) + P(X = Y) / 2 over every pair of an X score and a Y score."""
    x = np.sort(np.asarray(x, dtype=float))
    y = np.sort(np.asarray(y, dtype=float))
    if not len(x) or not len(y):
        return float("nan")
    below = np.searchsorted(y, x, side="left")  # Y scores strictly below each X score
    not_above = np.searchsorted(y, x, side="right")
    return float((below.sum() + 0.5 * (not_above - below).sum()) / (len(x) * len(y)))


def improvement_ci(
    x_groups: Groups, y_groups: Groups, replicates: int = REPLICATES, seed: int = SEED
) -> tuple[float, float, float]:
    """(P(X > Y), lower and upper 95% bound), X and Y resampled independently (hierarchical bootstrap)."""
    return _two_sample_ci(x_groups, y_groups, probability_of_improvement, replicates, seed)


def _two_sample_ci(
    x_groups: Groups, y_groups: Groups, compare: Callable[[np.ndarray, np.ndarray], float], replicates: int, seed: int
) -> tuple[float, float, float]:
    """(compare(X, Y) of all scores pooled, lower and upper 95% bound), X and Y resampled independently."""
    x_groups, y_groups = _clean(list(x_groups)), _clean(list(y_groups))
    x_groups = [x_groups] if isinstance(x_groups, np.ndarray) else x_groups
    y_groups = [y_groups] if isinstance(y_groups, np.ndarray) else y_groups
    if not len(x_groups) or not len(y_groups):
        return float("nan"), float("nan"), float("nan")
    rng = np.random.default_rng(seed)
    point = float(compare(_flatten(x_groups), _flatten(y_groups)))
    with np.errstate(invalid="ignore"):  # inf - inf in a draw: nan, left out by _interval
        draws = np.array([compare(_resample(x_groups, rng), _resample(y_groups, rng)) for _ in range(replicates)])
    low, high = _interval(draws)
    return point, low, high


def ratio(pairs: np.ndarray) -> float:
    """Sum of the first column over the sum of the second (``inf`` when that is 0): a rate per unit of the second."""
    pairs = np.asarray(pairs, dtype=float).reshape(-1, 2)
    total = float(pairs[:, 1].sum())
    return float(pairs[:, 0].sum()) / total if total > 0 else float("inf")


def difference_ci(
    x_groups: Groups,
    y_groups: Groups,
    replicates: int = REPLICATES,
    seed: int = SEED,
    statistic: Callable[[np.ndarray], float] = mean,
) -> tuple[float, float, float]:
    """(statistic of X - statistic of Y, lower and upper 95% bound), X and Y resampled independently (hierarchical
    bootstrap)."""
    return _two_sample_ci(x_groups, y_groups, lambda x, y: statistic(x) - statistic(y), replicates, seed)


def family_prediction_interval(
    families: Sequence[np.ndarray], replicates: int = REPLICATES, seed: int = SEED
) -> tuple[float, float]:
    """The 95% interval a *fresh* family's mean should fall in: a family drawn at random, then its episodes
    resampled (what the mean of one more family of the same size would read), from ``families`` of one method."""
    families = [np.asarray(f, dtype=float) for f in families if len(f)]
    if not families:
        return float("nan"), float("nan")
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(replicates):
        family = families[int(rng.integers(len(families)))]
        draws.append(float(np.mean(family[rng.integers(len(family), size=len(family))])))
    low, high = np.quantile(draws, [(1 - LEVEL) / 2, (1 + LEVEL) / 2])
    return float(low), float(high)


def leave_one_family_out(families: Sequence[np.ndarray]) -> tuple[int, int]:
    """(families whose mean falls inside the prediction interval of the others, families checked): the check that
    the interval holds on a family it did not see. Needs at least 3 families (else (0, 0))."""
    families = [np.asarray(f, dtype=float) for f in families if len(f)]
    if len(families) < 3:
        return 0, 0
    inside = 0
    for i, family in enumerate(families):
        low, high = family_prediction_interval(families[:i] + families[i + 1 :])
        inside += low - 1e-12 <= float(np.mean(family)) <= high + 1e-12
    return inside, len(families)
