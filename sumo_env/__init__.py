"""sumo_env: reinforcement learning for automated driving through roundabouts, on SUMO and highway-env.

``import sumo_env`` registers ``sumo_env/Roundabout-v0`` with Gymnasium (idempotently).
"""

from __future__ import annotations

import gymnasium as gym

from sumo_env.config import EnvConfig, RewardConfig
from sumo_env.errors import ActionError, ConfigError, ScenarioError, SumoEnvError, UsageError

__version__ = "0.1.0"
ENV_ID = "sumo_env/Roundabout-v0"

if ENV_ID not in gym.registry:
    # The env enforces reset-before-step itself, with the project's UsageError (Gymnasium's wrapper would raise its own).
    gym.register(id=ENV_ID, entry_point="sumo_env.env:DrivingEnv", order_enforce=False)


def parallel_env(egos: int = 4, max_cycles: int | None = None, **options: object):
    """A PettingZoo ``ParallelEnv`` of ``egos`` automated vehicles in one SUMO simulation (:mod:`sumo_env.parallel`);
    ``options`` are the env's (``scenario=...``, ...). Needs the ``multiagent`` extra (pettingzoo)."""
    try:
        from sumo_env.parallel import ParallelEgos
    except ImportError as exc:
        raise ConfigError(f"parallel_env needs pettingzoo: pip install -e '.[multiagent]' in a checkout ({exc})") from exc
    return ParallelEgos(egos, max_cycles=max_cycles, **options)


__all__ = [
    "ENV_ID",
    "ActionError",
    "ConfigError",
    "EnvConfig",
    "RewardConfig",
    "ScenarioError",
    "SumoEnvError",
    "UsageError",
    "parallel_env",
]
