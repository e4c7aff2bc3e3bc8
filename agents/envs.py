"""Environment factories for training and evaluation (light: no torch import, so workers start fast)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym

import sumo_env
from sumo_env.scenarios import Scenario


def make_env(
    backend: str,
    scenario: str | Scenario,
    env_options: dict[str, Any] | None = None,
    render_mode: str | None = None,
    safety_layer: bool = False,
    objective: str = "env",
    safety_penalty: float = 0.0,
    lagrangian: Any = None,
) -> gym.Env:
    """One driving env (the env checker is Gymnasium's default: on), behind the safety layer if asked, with the
    training objective's reward (:mod:`agents.objective`), less ``safety_penalty`` per action the layer
    replaced, less the Lagrangian cost of its safety events (``lagrangian``: a
    :class:`~agents.lagrangian.LagrangianConfig`, outermost; training only)."""
    env = gym.make(sumo_env.ENV_ID, backend=backend, scenario=scenario, render_mode=render_mode, **(env_options or {}))
    return wrap(env, safety_layer, objective, safety_penalty, lagrangian)


def wrap(
    env: gym.Env, safety_layer: bool = False, objective: str = "env", safety_penalty: float = 0.0, lagrangian: Any = None
) -> gym.Env:
    """``env`` behind the training wrappers :func:`make_env` names (also each slot of a many-vehicle simulation)."""
    if safety_layer:
        from agents.safety import SafetyLayer

        env = SafetyLayer(env)
    if objective == "driving-score":
        from agents.objective import DrivingScoreReward

        env = DrivingScoreReward(env)
    if safety_layer and safety_penalty:
        from agents.safety import InterventionCost

        env = InterventionCost(env, safety_penalty)
    if lagrangian is not None:
        from agents.lagrangian import LagrangianCost

        env = LagrangianCost(env, lagrangian)
    return env


def env_factory(
    backend: str,
    scenario: str | Scenario,
    env_options: dict[str, Any] | None = None,
    rank: int = 0,
    safety_layer: bool = False,
    objective: str = "env",
    safety_penalty: float = 0.0,
    lagrangian: Any = None,
) -> Callable[[], gym.Env]:
    """A picklable factory for vector-env workers (each worker process owns one simulation).

    In a worker process it pins the worker to CPU ``rank`` (modulo the CPUs this process may
    use) and keeps BLAS to one thread: unpinned, the scheduler often wakes a worker on the
    other worker's core, and on a machine with as many cores as envs that costs a good part of
    the second env's speed-up (the benchmark, ``python -m tools.bench``, measures both).
    """
    return _Factory(backend, scenario, dict(env_options or {}), rank, safety_layer, objective, safety_penalty, lagrangian)


class _Factory:
    def __init__(
        self,
        backend: str,
        scenario: str | Scenario,
        env_options: dict[str, Any],
        rank: int,
        safety_layer: bool,
        objective: str,
        safety_penalty: float = 0.0,
        lagrangian: Any = None,
    ):
        self.backend, self.scenario, self.env_options, self.rank = backend, scenario, env_options, rank
        self.safety_layer, self.objective, self.safety_penalty = safety_layer, objective, safety_penalty
        self.lagrangian = lagrangian

    def __call__(self) -> gym.Env:
        import multiprocessing
        import signal

        if multiprocessing.current_process().name != "MainProcess":
            # a worker: Ctrl-C is the parent's to handle (it saves the model, then closes us)
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            _limit_threads()
            _pin(self.rank)
        return make_env(
            self.backend,
            self.scenario,
            self.env_options,
            safety_layer=self.safety_layer,
            objective=self.objective,
            safety_penalty=self.safety_penalty,
            lagrangian=self.lagrangian,
        )


def _pin(rank: int) -> None:
    import os

    if hasattr(os, "sched_setaffinity"):
        cpus = sorted(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpus[rank % len(cpus)]})


def _limit_threads() -> None:
    """Keep BLAS pools in a worker to one thread: two cores shared by N workers oversubscribe otherwise."""
    import os

    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")
