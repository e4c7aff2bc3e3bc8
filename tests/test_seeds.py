"""The seed partition (agents.seeds), stated literally: the documented ranges never overlap."""

import pytest

from agents import seeds
from sumo_env.errors import ConfigError


def test_documented_seeds():
    assert seeds.test_seed(0, 0) == 1_000_000
    assert seeds.test_seed(2, 7) == 1_200_007  # family stride 100,000
    assert seeds.validation_seed(0, 0) == 1_010_000_000
    assert seeds.validation_seed(3, 1) == 1_010_300_001
    assert seeds.demonstration_seed(0, 0, 0) == 2_020_000_000
    assert seeds.demonstration_seed(2, 5, 9) == 2_040_005_009


def test_ranges_are_disjoint_and_within_sumos_seed_range():
    corners = {
        "training": [0, seeds.training_seed(9_999, 89) + seeds.MAX_ENVS - 1],
        "test": [seeds.test_seed(0, 0), seeds.test_seed(9_999, 99_999)],
        "validation": [seeds.validation_seed(0, 0), seeds.validation_seed(9_999, 99_999)],
        "demonstration": [seeds.demonstration_seed(0, 0, 0), seeds.demonstration_seed(9, 9_999, 999)],
    }
    for purpose, values in corners.items():
        assert all(seeds.purpose(v) == purpose for v in values), purpose
        assert all(v < 2**31 - 1 for v in values)
    spans = sorted(corners.values())
    assert all(a[1] < b[0] for a, b in zip(spans, spans[1:], strict=False))


def test_the_largest_training_seed_is_below_the_limit():
    assert seeds.training_seed(5, 0) == 5 and seeds.training_seed(5, 2) == 20_005
    largest = seeds.training_seed(seeds.MAX_RUN_SEED - 1, seeds.MAX_PARTS - 1) + seeds.MAX_ENVS - 1
    assert largest == 9_999 + 890_000 + 63 < seeds.TRAIN_SEED_LIMIT == seeds.EVAL_SEED_BASE == 1_000_000


def test_families_of_100_episodes_or_more_do_not_overlap():
    first = {seeds.test_seed(0, k) for k in range(200)}
    second = {seeds.test_seed(1, k) for k in range(200)}
    assert not first & second


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: seeds.check_run_seed(-1), r"--seed must be an integer in \[0, 10,000\), got -1"),
        (lambda: seeds.check_run_seed(True), "got True"),
        (lambda: seeds.test_seed(0, 100_000), "episode 100000 is outside it"),
        (lambda: seeds.demonstration_seed(10, 0, 0), "at most 10 rounds"),
        (lambda: seeds.demonstration_seed(0, 0, 1_000), "at most 1,000 episodes"),
        (lambda: seeds.training_seed(0, 90), "at most 90 parts"),
    ],
)
def test_out_of_range_is_refused(call, match):
    with pytest.raises(ConfigError, match=match):
        call()


def test_an_unseeded_first_reset_draws_a_training_seed_never_a_test_seed():
    import numpy as np

    from agents import seeds
    from sumo_env.backends.pool import UNSEEDED_SEED_LIMIT, StatePool

    assert UNSEEDED_SEED_LIMIT == seeds.TRAIN_SEED_LIMIT

    class Host:
        def restart(self, seed):
            self.seed = seed

        def simulate(self, seconds):
            pass

        def save(self, slot):
            pass

        def load(self, slot):
            pass

    for k in range(200):
        host = Host()
        StatePool(host, warmup=0.0).begin_episode(None, np.random.default_rng(k))
        assert seeds.purpose(host.seed) == "training"
