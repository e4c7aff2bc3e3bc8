"""The seed partition: which simulator seeds each purpose may use, defined and checked in one place.

A run seeded ``s`` (``train --seed s``, ``s`` in ``[0, MAX_RUN_SEED)``) draws its episodes
from disjoint ranges, so no test episode is ever met in training, in the imitation
warm start's demonstrations or in validation:

===================  =================================================  ==============================
purpose              seed of episode ``k``                              range
===================  =================================================  ==============================
training             ``s + 10,000 p + r`` (resume part ``p``, env ``r``)  ``[0, 1,000,000)``
test family ``f``    ``1,000,000 + 100,000 f + k``                      ``[1,000,000, 1,001,000,000)``
validation family    ``1,010,000,000 + 100,000 f + k``                  ``[1,010,000,000, 2,010,000,000)``
demonstrations       ``2,020,000,000 + 10,000,000 d + 1,000 s + k``     ``[2,020,000,000, 2,120,000,000)``
===================  =================================================  ==============================

(``d``: the warm start's round, ``f``: the family, by default the run's own seed.) Only
the first reset of a training env is seeded; its later episodes draw from the env's own
generator, which the seed fixes. Every seed is below ``2**31 - 1``, SUMO's limit, so none
wraps around onto another.
"""

from __future__ import annotations

from sumo_env.errors import ConfigError

#: ``--seed`` of a run, and test / validation family numbers, are in ``[0, MAX_RUN_SEED)``.
MAX_RUN_SEED = 10_000
#: A resumed run's envs are seeded this far from the previous part's.
RESUME_SEED_STRIDE = 10_000
#: At most this many parts (the first run and its resumes).
MAX_PARTS = 90
#: Envs per run at most (``--n-envs``).
MAX_ENVS = 64
#: Training env seeds stay below this: MAX_RUN_SEED + RESUME_SEED_STRIDE * (MAX_PARTS - 1) + MAX_ENVS does (tested).
TRAIN_SEED_LIMIT = 1_000_000
#: Test episode ``k`` of family ``f``: ``EVAL_SEED_BASE + FAMILY_SIZE * f + k``.
EVAL_SEED_BASE = 1_000_000
#: Episodes per test or validation family.
FAMILY_SIZE = 100_000
#: Validation episode ``k`` of family ``f``: ``VALIDATION_SEED_BASE + FAMILY_SIZE * f + k``.
VALIDATION_SEED_BASE = 1_010_000_000
#: Demonstration episode ``k`` of round ``d`` for run seed ``s``:
#: ``DEMO_SEED_BASE + DEMO_ROUND_STRIDE * d + DEMO_EPISODES * s + k``.
DEMO_SEED_BASE = 2_020_000_000
DEMO_ROUND_STRIDE = 10_000_000
DEMO_EPISODES = 1_000
#: Rounds of a warm start (behaviour cloning, then DAgger rounds) that have their own demonstration seeds.
MAX_DEMO_ROUNDS = 10
SPLITS = ("test", "validation")


def check_run_seed(seed: int, what: str = "--seed") -> int:
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < MAX_RUN_SEED:
        raise ConfigError(f"{what} must be an integer in [0, {MAX_RUN_SEED:,}), got {seed!r}")
    return seed


def training_seed(seed: int, part: int) -> int:
    """The seed of env 0 of part ``part`` of a run (env ``r`` gets it plus ``r``, ``r`` < MAX_ENVS)."""
    check_run_seed(seed)
    if not 0 <= part < MAX_PARTS:
        raise ConfigError(f"a run has at most {MAX_PARTS} parts (the first and its resumes); this would be part {part + 1}")
    return seed + RESUME_SEED_STRIDE * part


def episode_seed(split: str, family: int, episode: int) -> int:
    """The seed of episode ``episode`` of test or validation family ``family``."""
    if split not in SPLITS:
        raise ConfigError(f"split must be one of {', '.join(SPLITS)}, got {split!r}")
    check_run_seed(family, f"{split} family")
    if not 0 <= episode < FAMILY_SIZE:
        raise ConfigError(f"a {split} family has {FAMILY_SIZE:,} episodes; episode {episode} is outside it")
    base = EVAL_SEED_BASE if split == "test" else VALIDATION_SEED_BASE
    return base + FAMILY_SIZE * family + episode


def test_seed(family: int, episode: int) -> int:
    return episode_seed("test", family, episode)


def validation_seed(family: int, episode: int) -> int:
    return episode_seed("validation", family, episode)


def demonstration_seed(round_: int, seed: int, episode: int) -> int:
    """The seed of demonstration episode ``episode`` of warm-start round ``round_`` for run seed ``seed``."""
    check_run_seed(seed)
    if not 0 <= round_ < MAX_DEMO_ROUNDS:
        raise ConfigError(f"a warm start has at most {MAX_DEMO_ROUNDS} rounds (pretrain.dagger_rounds <= {MAX_DEMO_ROUNDS - 1})")
    if not 0 <= episode < DEMO_EPISODES:
        raise ConfigError(f"a warm-start round has at most {DEMO_EPISODES:,} episodes of its own seeds: lower pretrain.steps")
    return DEMO_SEED_BASE + DEMO_ROUND_STRIDE * round_ + DEMO_EPISODES * seed + episode


def purpose(seed: int) -> str:
    """Which range ``seed`` is in: "training", "test", "validation", "demonstration" (or "unused")."""
    if 0 <= seed < TRAIN_SEED_LIMIT:
        return "training"
    if EVAL_SEED_BASE <= seed < EVAL_SEED_BASE + FAMILY_SIZE * MAX_RUN_SEED:
        return "test"
    if VALIDATION_SEED_BASE <= seed < VALIDATION_SEED_BASE + FAMILY_SIZE * MAX_RUN_SEED:
        return "validation"
    if DEMO_SEED_BASE <= seed < DEMO_SEED_BASE + DEMO_ROUND_STRIDE * MAX_DEMO_ROUNDS:
        return "demonstration"
    return "unused"
