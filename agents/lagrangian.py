"""Constrained RL on top of SB3: a cost per safety event, a cost budget, and a learned Lagrange multiplier.

The problem is ``max E[return]`` subject to ``E[cost per episode] <= cost_limit``, where the
cost of a step is the number of safety events in it: an at-fault collision
(:func:`sumo_env.frame.collision_at_fault`) and a right-of-way violation
(:func:`sumo_env.frame.right_of_way_violation`), the events the evaluation's safety rate
counts, and optionally a **near miss** (``near_miss_cost`` > 0): the step on which the ego, moving,
comes under ``near_miss_ttc`` seconds to collision (``info["ttc"]``) from above, weighted
``near_miss_cost``; one near miss per approach, whether or not a collision follows. Near misses
are the traffic-conflict technique's surrogate of a collision (Hayward 1972): many more
episodes show one than end in a crash, so the cost reaches the car-following errors (closing
on the car ahead too fast) that a collision-only cost signals rarely. ``yield_gap`` above the
evaluation's 2 s makes the constraint stricter than the test: an entry ahead of a priority
vehicle under ``yield_gap`` seconds from the conflict point costs an event (a margin for a
deterministic policy whose training episodes are driven with exploration noise).

Its Lagrangian ``E[return] - lambda (E[cost] - cost_limit)`` is maximised by the policy with ``lambda``
fixed, and minimised in ``lambda >= 0`` by gradient steps, the way PPO-Lagrangian does it (Ray, Achiam &
Amodei, *Benchmarking Safe Exploration*, 2019; OmniSafe's ``PPOLag``):

* every step the training reward becomes ``r - lambda * cost_scale * cost``
  (:class:`LagrangianCost`, the outermost env wrapper, so that it works the same in the
  training process and in the parallel-rollout workers);
* after every rollout (off-policy algorithms, whose rollouts are a step or a few: once
  :data:`OFF_POLICY_UPDATE_STEPS` env steps have passed since the last update)
  :class:`agents.callbacks.MultiplierUpdate` sets
  ``lambda <- max(0, lambda + multiplier_lr * (mean episode cost of the rollout - cost_limit))``
  and hands it to every env; ``lagrangian.json`` in the run folder keeps its history, and
  ``--resume`` continues from the last value. With ``multiplier_kp`` or ``multiplier_kd`` above 0
  the update is PID-Lagrangian's (:class:`Multiplier`): that sum is its integral term, to which a
  proportional and a derivative term of the recent costs are added.

**A floor on success** (``min_success`` > 0): a second constraint, ``E[arrived] >= min_success``, with its own
multiplier ``nu`` (0 at the start): the step on which an episode ends at the exit earns ``nu * cost_scale``, and after
every rollout ``nu <- clip(nu + success_lr * (min_success - share of the rollout's episodes that arrived), 0,
max_success_multiplier)``. The cost constraint alone has an equilibrium at a standstill: a driver that stops short of
the ring causes no event, so the cost stays under the budget and its multiplier falls only by
``multiplier_lr * cost_limit`` a rollout, while every entry still costs ``lambda * cost_scale`` -- from a multiplier
near its bound that takes thousands of rollouts, and a seed that stops early never drives again. The floor prices
exactly that corner: the arrival bonus grows while too few episodes arrive, and falls back to 0 once enough do, so a
driving policy's objective is the cost-constrained one again. The floor belongs near the share a driving policy
reaches (0.9 on the roundabout): the constraint is met at the floor, so a low one (0.3) holds a falling policy there
instead of bringing it back to driving (docs/lab-notes.md, section 31).

With ``cost_scale`` the multiplier is in units of the shaped reward's collision cost
(``lambda = 1``: an event costs ``cost_scale``); the multiplier rises while the policy
causes more events than the budget allows and falls back once it causes fewer, so the
penalty is as large as the budget needs instead of fixed by hand. Evaluation never uses it.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import gymnasium as gym
import numpy as np

from sumo_env.config import check_types
from sumo_env.errors import ConfigError
from sumo_env.frame import STANDING_SPEED, YIELD_GAP

HISTORY_FILE = "lagrangian.json"
_T = TypeVar("_T")
#: DDPG and the like collect a step per rollout: their multiplier steps once per this many env steps instead (PPO's
#: rollout length here), so that one step averages over episodes as an on-policy rollout's does.
OFF_POLICY_UPDATE_STEPS = 2048
#: The widest margin ``yield_gap`` may ask for (s): beyond it nearly every entry of a busy ring would cost.
MAX_YIELD_GAP = 6.0


@dataclass(frozen=True)
class LagrangianConfig:
    """``lagrangian:`` of a run config: the cost budget and how the multiplier learns."""

    cost_limit: float = 0.01
    """The budget: safety events per training episode the policy may cause on average."""
    multiplier_init: float = 1.0
    """The multiplier's first value."""
    multiplier_lr: float = 2.0
    """Its step per rollout, per event per episode above (or below) the budget."""
    cost_scale: float = 100.0
    """Reward units one event costs at multiplier 1."""
    max_multiplier: float = 100.0
    """An upper bound on the multiplier (a policy that cannot meet the budget must not blow the reward up)."""
    near_miss_cost: float = 0.0
    """The cost of a near miss in events (0: near misses cost nothing)."""
    near_miss_ttc: float = 1.5
    """A near miss: the moving ego's TTC falls below this (s); the driving score's TTC bound by default."""
    yield_gap: float = YIELD_GAP
    """An entry costs an event when a priority vehicle was under this many seconds from the conflict point
    (``info["right_of_way_gap"]``); the evaluation's violation rule by default (2 s). Above it, the constraint is
    stricter than the test (a margin for a deterministic policy trained with exploration noise)."""
    multiplier_kp: float = 0.0
    """PID-Lagrangian's proportional gain (:class:`Multiplier`; 0: none): the multiplier rises at once by this times
    the recent excess of the cost over the budget, and falls below the accumulated price while the cost is under it."""
    multiplier_kd: float = 0.0
    """PID-Lagrangian's derivative gain (0: none): the multiplier rises by this times the recent rise of the cost."""
    pid_ema: float = 0.95
    """The smoothing of the proportional and derivative terms' costs (an exponential moving average per update,
    OmniSafe's 0.95)."""
    pid_delay: int = 10
    """The derivative term's rise is over this many updates (OmniSafe's ``pid_d_delay``)."""
    min_success: float = 0.0
    """The floor on the share of training episodes that end at the exit (0: no such constraint); below it the
    arrival bonus's multiplier rises (the module's docstring)."""
    success_lr: float = 1.0
    """The arrival multiplier's step per rollout, per unit of the share of arrivals under (or over) ``min_success``."""
    max_success_multiplier: float = 3.0
    """An upper bound on the arrival multiplier (in units of ``cost_scale``, as the cost's)."""

    def __post_init__(self) -> None:
        check_types(self, "lagrangian")
        if not self.cost_limit >= 0 or not self.multiplier_init >= 0 or not self.multiplier_lr > 0:
            raise ConfigError(
                "lagrangian: cost_limit and multiplier_init must be >= 0 and multiplier_lr > 0, got "
                f"{self.cost_limit}, {self.multiplier_init}, {self.multiplier_lr}"
            )
        if not 0 < self.cost_scale <= 1e4 or not self.multiplier_init <= self.max_multiplier <= 1e4:
            raise ConfigError(
                f"lagrangian: cost_scale must be in (0, 1e4] and max_multiplier in [multiplier_init, 1e4], got "
                f"{self.cost_scale}, {self.max_multiplier}"
            )
        if not YIELD_GAP <= self.yield_gap <= MAX_YIELD_GAP:
            raise ConfigError(
                f"lagrangian: yield_gap must be in [{YIELD_GAP:g}, {MAX_YIELD_GAP:g}] s (the evaluation's violation rule "
                f"at least), got {self.yield_gap}"
            )
        if not 0 <= self.near_miss_cost <= 10 or not 0 < self.near_miss_ttc <= 10:
            raise ConfigError(
                "lagrangian: near_miss_cost must be in [0, 10] and near_miss_ttc in (0, 10] s, got "
                f"{self.near_miss_cost}, {self.near_miss_ttc}"
            )
        if not 0 <= self.multiplier_kp <= 1e4 or not 0 <= self.multiplier_kd <= 1e4:
            raise ConfigError(
                f"lagrangian: multiplier_kp and multiplier_kd must be in [0, 1e4], got {self.multiplier_kp}, {self.multiplier_kd}"
            )
        if not 0 <= self.min_success < 1 or not 0 < self.success_lr <= 100 or not 0 < self.max_success_multiplier <= 1e4:
            raise ConfigError(
                "lagrangian: min_success must be in [0, 1), success_lr in (0, 100] and max_success_multiplier in "
                f"(0, 1e4], got {self.min_success}, {self.success_lr}, {self.max_success_multiplier}"
            )
        if not 0 <= self.pid_ema < 1 or not 1 <= self.pid_delay <= 1000:
            raise ConfigError(
                f"lagrangian: pid_ema must be in [0, 1) and pid_delay in [1, 1000] updates, got {self.pid_ema}, {self.pid_delay}"
            )


class Multiplier:
    """The Lagrange multiplier's update after each rollout, from the rollout's mean episode cost ``J``.

    PID-Lagrangian (Stooke, Achiam & Abbeel, *Responsive Safety in Reinforcement Learning by PID Lagrangian
    Methods*, ICML 2020, Algorithm 2; OmniSafe's ``PIDLagrangian``), with ``d`` the budget::

        I      <- clip(I + multiplier_lr * (J - d), 0, max_multiplier)     # the plain gradient step
        P      <- pid_ema * P + (1 - pid_ema) * (J - d)
        C      <- pid_ema * C + (1 - pid_ema) * J
        lambda =  clip(multiplier_kp * P + I + multiplier_kd * max(0, C - C[pid_delay updates ago]), 0, max_multiplier)

    With ``multiplier_kp = multiplier_kd = 0`` (the default) ``lambda = I``: the plain update. The integral starts
    at ``multiplier_init`` (or, resumed, where the run left it: :meth:`state`); P and C at 0. ``success`` is the
    arrival multiplier of ``min_success`` (plain gradient steps from 0; 0 throughout without the floor).
    """

    def __init__(self, config: LagrangianConfig, value: float | None = None, state: dict[str, Any] | None = None):
        self.config = config
        self.value = config.multiplier_init if value is None else float(value)
        state = state or {}
        self.integral = float(state.get("integral", self.value))
        self.excess = float(state.get("excess", 0.0))
        self.cost = float(state.get("cost", 0.0))
        self.costs = [float(c) for c in state.get("costs", [])][-config.pid_delay :] or [0.0]
        self.success = float(state.get("success_multiplier", 0.0)) if config.min_success > 0 else 0.0

    def update(self, cost: float, arrived: float | None = None) -> float:
        """The multiplier after a rollout whose episodes cost ``cost`` on average and of which the share ``arrived``
        ended at the exit (the arrival multiplier steps only with a floor and a share)."""
        c = self.config
        if c.min_success > 0 and arrived is not None:
            step = c.success_lr * (c.min_success - float(arrived))
            self.success = float(np.clip(self.success + step, 0.0, c.max_success_multiplier))
        excess = cost - c.cost_limit
        self.integral = float(np.clip(self.integral + c.multiplier_lr * excess, 0.0, c.max_multiplier))
        self.excess = c.pid_ema * self.excess + (1.0 - c.pid_ema) * excess
        self.cost = c.pid_ema * self.cost + (1.0 - c.pid_ema) * cost
        rise = max(0.0, self.cost - self.costs[0])
        self.costs = (self.costs + [self.cost])[-c.pid_delay :]
        pid = c.multiplier_kp * self.excess + self.integral + c.multiplier_kd * rise
        self.value = float(np.clip(pid, 0.0, c.max_multiplier))
        return self.value

    def state(self) -> dict[str, Any]:
        """What a resumed run needs to go on with the same update (kept in ``lagrangian.json``)."""
        state = {"integral": self.integral, "excess": self.excess, "cost": self.cost, "costs": list(self.costs)}
        return {**state, "success_multiplier": self.success}


def step_cost(info: dict[str, Any], yield_gap: float = YIELD_GAP) -> float:
    """Safety events of one step: an at-fault collision and a right-of-way violation count one each; with
    ``yield_gap`` above the evaluation's 2 s, an entry ahead of a priority vehicle under ``yield_gap`` s counts as a
    violation."""
    cost = 0.0
    if info.get("collided") and info.get("collision_at_fault", True):
        cost += 1.0
    if info.get("right_of_way_violation") or float(info.get("right_of_way_gap", math.inf)) < yield_gap:
        cost += 1.0
    return cost


def near_miss(info: dict[str, Any], ttc: float) -> bool:
    """Whether the step's ``info`` is close to a collision: the moving ego's TTC under ``ttc`` s (a collision step is
    not: it is an event of its own)."""
    return not info.get("collided") and float(info.get("ttc", math.inf)) < ttc and float(info.get("speed", 0.0)) >= STANDING_SPEED


class LagrangianCost(gym.Wrapper):
    """Training reward minus ``multiplier * cost_scale * cost``, plus ``success_multiplier * cost_scale`` on the step
    an episode ends at the exit; ``info["cost"]`` is the step's cost."""

    def __init__(self, env: gym.Env, config: LagrangianConfig, multiplier: float | None = None):
        super().__init__(env)
        self.cost_scale = config.cost_scale
        self.multiplier = config.multiplier_init if multiplier is None else float(multiplier)
        self.near_miss_cost, self.near_miss_ttc = config.near_miss_cost, config.near_miss_ttc
        self.yield_gap = config.yield_gap
        self.success_multiplier = 0.0  # the arrival multiplier, set by the update as the multiplier is
        self._close = False

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        self._close = False
        return self.env.reset(**kwargs)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        cost = step_cost(info, self.yield_gap)
        if self.near_miss_cost > 0:
            close = near_miss(info, self.near_miss_ttc)
            if close and not self._close:
                cost += self.near_miss_cost
                info["near_miss"] = True
            self._close = close
        info["cost"] = cost
        reward = float(reward) - self.multiplier * self.cost_scale * cost
        if self.success_multiplier and (terminated or truncated) and info.get("is_success"):
            reward += self.success_multiplier * self.cost_scale
        return obs, reward, terminated, truncated, info


def _read_history(run_dir: Path, parse: Callable[[dict[str, Any]], _T]) -> _T | None:
    """``parse`` of a run's ``lagrangian.json``, None for a run without one; a file train did not write is a
    one-line :class:`ConfigError`."""
    path = run_dir / HISTORY_FILE
    if not path.is_file():
        return None
    try:
        return parse(json.loads(path.read_text()))
    except (ValueError, KeyError, TypeError) as exc:
        raise ConfigError(f"{path}: not a multiplier history written by train ({exc})") from exc


def history(run_dir: Path) -> list[dict[str, float]] | None:
    """A run's multiplier history (``lagrangian.json``: per multiplier step, the env steps, the episodes it
    averaged, their mean cost and the multiplier after it; with a success floor also the share of them that arrived
    and the arrival multiplier), None for a run without one."""
    keys, floor = ("steps", "episodes", "episode_cost", "multiplier"), ("success_rate", "success_multiplier")

    def rows(data: dict[str, Any]) -> list[dict[str, float]]:
        return [{k: float(row[k]) for k in keys + tuple(f for f in floor if f in row)} for row in data["history"]]

    return _read_history(run_dir, rows)


def resumed_multiplier(run_dir: Path, config: LagrangianConfig) -> Multiplier:
    """The multiplier's update as a run left it (``lagrangian.json``: its value and its PID state; a run written
    before the PID terms existed resumes with its value as the integral), or a fresh one for a run without one."""

    def parse(data: dict[str, Any]) -> Multiplier:
        state = data.get("pid")
        if state is not None and not isinstance(state, dict):
            raise TypeError("pid is not a mapping")
        return Multiplier(config, float(data["multiplier"]), state)

    resumed = _read_history(run_dir, parse)
    return Multiplier(config) if resumed is None else resumed
