"""A PettingZoo ``ParallelEnv`` of many automated vehicles in one SUMO simulation (the multi-agent convention).

Built by :func:`sumo_env.parallel_env`; the slots are :class:`sumo_env.multi.MultiEgoSim`'s, so each agent's
observation, reward, termination and truncation are the single-ego env's. An agent is one vehicle's episode,
named ``"av<slot>.<n>"`` (slot, then the slot's n-th vehicle): agents that finish leave ``agents``, and the next
vehicle of the slot joins under a new name when it has entered (in the step it enters, with reward 0 and its
first observation), so no agent comes back after it is done. ``possible_agents`` holds every agent of the current
simulation so far: it grows as vehicles join (PettingZoo asks it to hold every agent that appears). With
``max_cycles`` the simulation ends after that many steps: every live agent is truncated and no one joins.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from sumo_env.errors import ConfigError
from sumo_env.multi import MultiEgoSim


class ParallelEgos(ParallelEnv):
    """``egos`` automated vehicles in one SUMO simulation, PettingZoo's parallel API (module docstring)."""

    metadata = {"name": "sumo_env_parallel_v0", "render_modes": []}

    def __init__(self, egos: int, max_cycles: int | None = None, **options: Any):
        if max_cycles is not None and (isinstance(max_cycles, bool) or not isinstance(max_cycles, int) or max_cycles < 1):
            raise ConfigError(f"max_cycles must be a whole number >= 1 or None, got {max_cycles!r}")
        self.sim = MultiEgoSim(egos, **options)
        self.max_cycles = max_cycles
        self.agents: list[str] = []
        self.possible_agents: list[str] = []
        self._names: dict[int, str] = {}  # slot -> its live agent
        self._cycles = 0

    def observation_space(self, agent: str) -> spaces.Space:
        """Every agent's observation space: one object, the single-ego env's."""
        return self.sim.observation_space

    def action_space(self, agent: str) -> spaces.Space:
        """Every agent's action space: one object, the single-ego env's."""
        return self.sim.action_space

    def _join(self, slot: int) -> str:
        name = self.sim.slots[slot].vid
        self._names[slot] = name
        self.agents.append(name)
        self.possible_agents.append(name)
        return name

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        starts = self.sim.reset(seed)
        self.agents, self.possible_agents, self._names, self._cycles = [], [], {}, 0
        obs, infos = {}, {}
        for slot, start in starts.items():
            name = self._join(slot)
            obs[name], infos[name] = start.obs, start.info
        return obs, infos

    def step(self, actions: dict[str, np.ndarray]) -> tuple[dict, dict, dict, dict, dict]:
        by_slot = {slot: actions[name] for slot, name in self._names.items() if name in actions}
        missing = sorted(set(self._names.values()) - set(actions))
        if missing:
            raise ConfigError(f"no action for live agent(s) {', '.join(missing)}")
        steps, starts = self.sim.step(by_slot)
        self._cycles += 1
        last = self.max_cycles is not None and self._cycles >= self.max_cycles
        obs, rewards, terminated, truncated, infos = {}, {}, {}, {}, {}
        for slot, step in steps.items():
            name = self._names.pop(slot)
            obs[name], rewards[name], infos[name] = step.obs, step.reward, step.info
            terminated[name], truncated[name] = step.terminated, step.truncated or (last and not step.terminated)
            if terminated[name] or truncated[name]:
                self.agents.remove(name)
            else:
                self._names[slot] = name
        if not last:
            for slot, start in starts.items():
                name = self._join(slot)
                obs[name], rewards[name], infos[name] = start.obs, 0.0, start.info
                terminated[name] = truncated[name] = False
        else:
            self.agents = []
            self._names = {}
        return obs, rewards, terminated, truncated, infos

    def close(self) -> None:
        self.sim.close()
