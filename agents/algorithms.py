"""The learning algorithms ``train`` and ``evaluate`` know: one table, one entry per algorithm.

An entry says where the SB3 class lives, whether it learns on-policy (then its rollouts can be
collected the fast way and leave idle slots out: :mod:`agents.vecenv`, ``--egos``), the
hyperparameters only its zip saves (what tells a PPO zip from a TRPO one: SB3 would load
either as the other without a word), the keys of ours its hyperparameter file may hold beside
SB3's and how they become SB3 arguments, and any check of its own. Its defaults are
``hyperparams/<name>.yml`` (missing: SB3's). Adding an algorithm is one :class:`Algorithm` in
:data:`ALGORITHMS` (or :func:`register`), plus its hyperparameter file.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from sumo_env.errors import ConfigError


def _action_noise(params: dict[str, Any], action_dim: int) -> None:
    """``action_noise_sigma`` -> SB3's ``action_noise``: Gaussian exploration noise of that std on every action
    dimension, or of one std per dimension (a list, checked to be as long as the action)."""
    sigma = params.pop("action_noise_sigma", None)
    if sigma is not None:
        import numpy as np
        from stable_baselines3.common.noise import NormalActionNoise

        stds = np.asarray(sigma, dtype=float) if isinstance(sigma, list) else np.full(action_dim, float(sigma))
        if stds.shape != (action_dim,):
            raise ConfigError(f"hyperparams.action_noise_sigma has {stds.size} values for an action of {action_dim}")
        params["action_noise"] = NormalActionNoise(np.zeros(action_dim), stds)


#: Hyperparameter keys of ours that every algorithm takes (turned into SB3 arguments by :meth:`Algorithm.sb3_kwargs`).
COMMON_KEYS = ("learning_rate_final",)


def _learning_rate_schedule(params: dict[str, Any], cls: Callable[[], type]) -> None:
    """``learning_rate_final`` -> a learning rate annealed linearly from ``learning_rate`` (the SB3 class's default,
    ``cls()``, where the run sets none) at the first step to ``learning_rate_final`` at the last: SB3's
    ``LinearSchedule`` over its ``progress_remaining``, which a resumed run reads against its new total (a run resumed
    to its own target goes on where the schedule stood; one resumed to a larger total goes back up the line to where
    that total puts it)."""
    final = params.pop("learning_rate_final", None)
    if final is not None:
        from stable_baselines3.common.utils import LinearSchedule

        start = params["learning_rate"] if "learning_rate" in params else _default(cls(), "learning_rate")
        params["learning_rate"] = LinearSchedule(float(start), float(final), 1.0)


def _default(cls: type, name: str) -> Any:
    import inspect

    return inspect.signature(cls.__init__).parameters[name].default


def _ppo_checks(params: Mapping[str, Any]) -> None:
    if params.get("batch_size", 64) < 2:
        raise ConfigError("hyperparams.batch_size must be >= 2 for PPO (it normalises advantages over a minibatch)")


@dataclass(frozen=True)
class Algorithm:
    """One learning algorithm (module docstring)."""

    name: str
    module: str
    """The module holding the SB3 class (``stable_baselines3``, ``sb3_contrib``)."""
    class_name: str
    on_policy: bool
    """Rollouts of ``n_steps`` per update (PPO, TRPO), not a replay buffer fed step by step (DDPG)."""
    signature: tuple[str, ...]
    """Keys of a saved zip's ``data`` that only this algorithm writes."""
    absent: tuple[str, ...] = ()
    """Keys its zip never holds (for an algorithm that writes no key of its own: A2C's are a subset of PPO's)."""
    extra_keys: tuple[str, ...] = ()
    """Hyperparameter keys of ours, turned into SB3 arguments by ``to_sb3``."""
    to_sb3: Callable[[dict[str, Any], int], None] | None = None
    """Rewrites a copy of the hyperparameters in place (extra keys -> SB3 objects), given the action dimension."""
    check: Callable[[Mapping[str, Any]], None] | None = None
    """Checks of its own on the hyperparameters (raise :class:`ConfigError`)."""
    warm_start: bool = True
    """Whether :mod:`agents.pretrain` can clone a demonstrator into its policy (an actor-critic policy, or a
    deterministic actor with a target)."""

    def sb3_class(self) -> type:
        """The SB3 class; on-policy ones with the fast parallel rollouts (:func:`agents.vecenv.with_parallel_rollouts`)."""
        cls = getattr(importlib.import_module(self.module), self.class_name)
        if self.on_policy:
            from agents.vecenv import with_parallel_rollouts

            return with_parallel_rollouts(cls)
        return cls

    def sb3_kwargs(self, params: Mapping[str, Any], action_dim: int) -> dict[str, Any]:
        """The constructor arguments of the SB3 class from a run's hyperparameters (``policy`` left in)."""
        out = dict(params)
        _learning_rate_schedule(out, self.sb3_class)
        if self.to_sb3 is not None:
            self.to_sb3(out, action_dim)
        return out

    def saved(self, data: Mapping[str, Any]) -> bool:
        """Whether a zip's ``data`` looks written by this algorithm (:attr:`signature` in it, :attr:`absent` not)."""
        return all(k in data for k in self.signature) and not any(k in data for k in self.absent)


ALGORITHMS: dict[str, Algorithm] = {}


def register(algorithm: Algorithm) -> Algorithm:
    """Add (or replace) an algorithm of the table; returns it."""
    ALGORITHMS[algorithm.name] = algorithm
    return algorithm


def get(name: str) -> Algorithm:
    """The algorithm called ``name``, or a one-line :class:`ConfigError` naming the known ones."""
    try:
        return ALGORITHMS[name]
    except (KeyError, TypeError):
        raise ConfigError(f"unknown algorithm {name!r}; known: {', '.join(names())}") from None


def names() -> tuple[str, ...]:
    """The known algorithms, sorted."""
    return tuple(sorted(ALGORITHMS))


register(
    Algorithm(
        "ddpg",
        "stable_baselines3",
        "DDPG",
        on_policy=False,
        signature=("tau", "replay_buffer_class"),
        absent=("ent_coef",),  # SAC's zips hold DDPG's keys too
        extra_keys=("action_noise_sigma",),
        to_sb3=_action_noise,
    )
)
register(Algorithm("ppo", "stable_baselines3", "PPO", on_policy=True, signature=("clip_range", "n_epochs"), check=_ppo_checks))
register(Algorithm("trpo", "sb3_contrib", "TRPO", on_policy=True, signature=("cg_max_steps",)))
# SAC (the named extra row beside DDPG): a stochastic actor, so no warm start (agents.pretrain clones a
# deterministic actor and its target)
register(
    Algorithm("sac", "stable_baselines3", "SAC", on_policy=False, signature=("ent_coef", "target_entropy"), warm_start=False)
)
