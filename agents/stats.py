"""Statistics that mean something with a few training seeds (rliable's estimators, in numpy).

Agarwal et al., "Deep RL at the Edge of the Statistical Precipice" (NeurIPS 2021), and their
library rliable, recommend for few runs: the **interquartile mean** (the mean of the middle
50% of the scores; robust to an outlier run, less noisy than the median), **stratified
bootstrap confidence intervals**, and the **probability of improvement** P(X > Y) of one
method over another with its interval. A Student t interval over 3 runs (the previous
``compare``) gave intervals like 0.26 +- 1.11 on a [0, 1] score.

Here a method's scores come in groups: one group per training seed (run), each holding
that run's per-episode scores. The bootstrap is hierarchical ("over runs and episodes"):
each replicate draws runs with replacement, then episodes with replacement within each
drawn run, so both the seed-to-seed and the episode-to-episode variation reach the
interval. With one run it reduces to the bootstrap over episodes. The probability of
improvement compares episodes: P(a random episode of X scores higher than a random episode
of Y), ties counting one half (the Mann-Whitney U statistic over n x m pairs, as rliable's
``probability_of_improvement`` computes it over runs). Every interval is a 95% percentile
interval of :data:`REPLICATES` replicates with a fixed seed, so a table is reproducible.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

REPLICATES = 2000
LEVEL = 0.95
SEED = 0

Groups = Sequence[np.ndarray]


def iqm(values: np.ndarray) -> float:
    """Interquartile mean: the mean after dropping the lowest and highest 25% (``scipy.stats.trim_mean(x, 0.25)``)."""
    x = np.sort(np.asarray(values, dtype=float).ravel())
    cut = int(0.25 * len(x))
    return float(np.mean(x[cut : len(x) - cut])) if len(x) else float("nan")


def mean(values: np.ndarray) -> float:
    return float(np.mean(values))


def _resample(groups: Groups, rng: np.random.Generator) -> np.ndarray:
    """One hierarchical bootstrap replicate: runs with replacement, then episodes within each."""
    picks = rng.integers(len(groups), size=len(groups))
    return np.concatenate([groups[i][rng.integers(len(groups[i]), size=len(groups[i]))] for i in picks])


def bootstrap_ci(
    groups: Groups, statistic: Callable[[np.ndarray], float] = mean, replicates: int = REPLICATES, seed: int = SEED
) -> tuple[float, float, float]:
    """(statistic of all scores pooled, lower and upper 95% bound) by the hierarchical bootstrap."""
    groups = [np.asarray(g, dtype=float) for g in groups if len(g)]
    if not groups:
        return float("nan"), float("nan"), float("nan")
    rng = np.random.default_rng(seed)
    point = statistic(np.concatenate(groups))
    draws = np.array([statistic(_resample(groups, rng)) for _ in range(replicates)])
    low, high = np.quantile(draws, [(1 - LEVEL) / 2, (1 + LEVEL) / 2])
    return point, float(low), float(high)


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
    x_groups = [np.asarray(g, dtype=float) for g in x_groups if len(g)]
    y_groups = [np.asarray(g, dtype=float) for g in y_groups if len(g)]
    if not x_groups or not y_groups:
        return float("nan"), float("nan"), float("nan")
    rng = np.random.default_rng(seed)
    point = probability_of_improvement(np.concatenate(x_groups), np.concatenate(y_groups))
    draws = np.array([probability_of_improvement(_resample(x_groups, rng), _resample(y_groups, rng)) for _ in range(replicates)])
    low, high = np.quantile(draws, [(1 - LEVEL) / 2, (1 + LEVEL) / 2])
    return point, float(low), float(high)
