"""Environment factories for training and evaluation (light: no torch import, so workers start fast)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym

import sumo_env

#: Evaluation seeds start here; training seeds must stay below, so test episodes are never seen in training.
EVAL_SEED_BASE = 1_000_000


def make_env(backend: str, scenario: str, env_options: dict[str, Any] | None = None, render_mode: str | None = None) -> gym.Env:
    """One driving env (the env checker is Gymnasium's default: on)."""
    return gym.make(sumo_env.ENV_ID, backend=backend, scenario=scenario, render_mode=render_mode, **(env_options or {}))


def env_factory(backend: str, scenario: str, env_options: dict[str, Any] | None = None) -> Callable[[], gym.Env]:
    """A picklable factory for vector-env workers (each worker process owns one simulation)."""
    return _Factory(backend, scenario, dict(env_options or {}))


class _Factory:
    def __init__(self, backend: str, scenario: str, env_options: dict[str, Any]):
        self.backend, self.scenario, self.env_options = backend, scenario, env_options

    def __call__(self) -> gym.Env:
        import multiprocessing
        import signal

        if multiprocessing.current_process().name != "MainProcess":
            # a worker: Ctrl-C is the parent's to handle (it saves the model, then closes us)
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            _limit_threads()
        return make_env(self.backend, self.scenario, self.env_options)


def _limit_threads() -> None:
    """Keep BLAS pools in a worker to one thread: two cores shared by N workers oversubscribe otherwise."""
    import os

    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")


def eval_seed(seed: int, episode: int) -> int:
    """The seed of test episode ``episode`` for a run seeded ``seed``: disjoint from every training seed."""
    return EVAL_SEED_BASE + 100_000 * seed + episode
