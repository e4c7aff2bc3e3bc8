"""Many automated vehicles (AVs) in one SUMO simulation, each in its own episode: the slots of :class:`MultiEgoSim`.

A single-ego env restarts the traffic at every reset (a saved state), so each SUMO step gives one training
sample. Here ``egos`` slots share one simulation of the scenario's human traffic (the *shared-traffic* layout:
the AVs drive among the human drivers and add to their demand; lower ``demand_scale`` to keep the total),
and the traffic never restarts while the slots' episodes come and go:

* **Episodes.** Each slot runs the single-ego env's episode (:class:`~sumo_env.task.EpisodeTask`: the same
  observation, reward, termination and truncation). When its vehicle arrives, crashes, leaves the road or times
  out, the episode ends (a true terminal observation), the vehicle leaves the road, and a new vehicle is added at
  a random entry, bound for a random exit (the scenario's ego routes), with a new SUMO id.
* **Idle slots.** The new vehicle enters when a gap allows (SUMO's insertion), at the earliest in the next
  simulation step, and until it does the slot is *idle*: it takes no action, has no observation, reward or done,
  and :meth:`MultiEgoSim.step` reports nothing for it. A vehicle that enters keeps its depart speed for the rest
  of the control period it entered in (as the single-ego env's ego starts); the slot's episode begins at the end
  of that period (its reset observation). A vehicle that waits :data:`SPAWN_WAIT` seconds is taken off its entry
  and spawned again on a route drawn anew.
* **Fidelity.** An AV sees the other AVs as it sees any vehicle; an AV-AV collision ends both episodes, fault
  decided for each vehicle by the single-ego rule (:func:`sumo_env.frame.collision_at_fault`).
* **Seeding.** ``reset(seed)`` restarts SUMO with ``seed`` and draws every route from a generator seeded with it:
  the same seed, ``egos`` and actions give the same transitions.

Published evaluations stay single-ego (``sumo_env/Roundabout-v0``, seeded per episode); this class is for
training (``train --egos K``) and for mixed-autonomy studies.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from sumo_env import action as action_map
from sumo_env import observation
from sumo_env.backends.pool import UNSEEDED_SEED_LIMIT
from sumo_env.config import EnvConfig, from_mapping, replace
from sumo_env.errors import ConfigError, UsageError
from sumo_env.task import EpisodeTask

#: The most slots per entry edge of the scenario in the shared layout (``egos`` is refused above ``entries x`` this).
EGOS_PER_ENTRY = 4
#: Where the slots drive: "shared" (among one network's human drivers) or "tiled" (one copy of the network each).
LAYOUTS = ("shared", "tiled")
#: The most copies of a network a tiled simulation holds.
MAX_COPIES = 64
#: Seconds a slot's new vehicle may wait at its entry before it is spawned at another.
SPAWN_WAIT = 10.0
#: Seconds ``reset`` may take to get every slot's first vehicle onto the road.
RESET_WAIT = 120.0


@dataclass
class SlotStep:
    """What one slot's step gave: the single-ego env's ``step`` result."""

    obs: np.ndarray
    reward: float
    terminated: bool
    truncated: bool
    info: dict[str, Any]


@dataclass
class SlotStart:
    """A slot's new episode: the single-ego env's ``reset`` result."""

    obs: np.ndarray
    info: dict[str, Any]


def _tiled(scenario: Any, copies: int) -> Any:
    """``scenario`` on ``copies`` disconnected copies of its network (:func:`~sumo_env.backends.sumo.network.tile_network`),
    each with the scenario's own demand and ego routes."""
    import dataclasses
    import tempfile
    from pathlib import Path

    from sumo_env.backends.sumo.network import tile_network

    if scenario.network is None:
        raise ConfigError(f"scenario {scenario.name} has no SUMO network to tile")
    if scenario.routes is not None:
        raise ConfigError(f"scenario {scenario.name} brings its own route file: layout 'tiled' cannot copy its demand")
    network = tile_network(scenario.network, copies, Path(tempfile.gettempdir()) / "sumo_env_tiled")
    # the backend draws from every copy's routes; each slot keeps its copy's, within the scenario's own lists
    return dataclasses.replace(scenario, network=network, ego=dataclasses.replace(scenario.ego, entries=(), exits=()))


def check_egos(egos: Any, limit: int | None = None, minimum: int = 1) -> int:
    """``egos`` checked: a whole number from ``minimum`` to ``limit``; a one-line :class:`ConfigError` otherwise."""
    if isinstance(egos, bool) or not isinstance(egos, (int, np.integer)):
        raise ConfigError(f"egos must be a whole number of automated vehicles (>= {minimum}), got {egos!r}")
    if egos < minimum:
        raise ConfigError(f"egos must be >= {minimum}, got {egos}")
    if limit is not None and egos > limit:
        raise ConfigError(f"egos={egos} is more than this scenario's entries hold at once (at most {limit})")
    return int(egos)


def check_tile_demand(tile_demand: Any) -> tuple[float, ...]:
    """``tile_demand`` checked: a list of at most :data:`MAX_COPIES` demand multipliers in [0, ``MAX_DEMAND_SCALE``]
    (empty: every copy at the run's ``demand_scale``); a one-line :class:`ConfigError` otherwise."""
    from sumo_env.config import MAX_DEMAND_SCALE

    if not isinstance(tile_demand, list | tuple):
        raise ConfigError(f"tile_demand must be a list of demand multipliers, one per tiled copy, got {tile_demand!r}")
    if len(tile_demand) > MAX_COPIES:
        raise ConfigError(f"tile_demand: at most {MAX_COPIES} multipliers (one per copy), got {len(tile_demand)}")
    out = []
    for value in tile_demand:
        if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
            raise ConfigError(f"tile_demand's multipliers must be numbers, got {value!r}")
        if not 0 <= float(value) <= MAX_DEMAND_SCALE:
            raise ConfigError(f"tile_demand's multipliers must be in [0, {MAX_DEMAND_SCALE:g}], got {value!r}")
        out.append(float(value))
    return tuple(out)


class MultiEgoSim:
    """``egos`` automated vehicles, each in its own episode, in one SUMO simulation (module docstring).

    ``options`` are the env's (:class:`~sumo_env.config.EnvConfig`); the backend is SUMO. Slots are numbered
    0..egos-1; :meth:`reset` begins an episode in every slot, :meth:`step` takes the actions of the running slots.
    ``egos=0`` runs the human traffic alone (a mixed-autonomy study's baseline). ``tile_demand`` (tiled layout
    only): copy ``k``'s human demand is also multiplied by ``tile_demand[k % len(tile_demand)]``, a spread of
    traffic densities in one simulation (``[1, 1.5, 2]``: copies 0, 3, 6 at the run's demand, ...).
    """

    def __init__(self, egos: int, layout: str = "shared", tile_demand: Any = (), **options: Any):
        from sumo_env.backends.sumo import SumoBackend
        from sumo_env.backends.sumo.backend import Slot

        egos = check_egos(egos, minimum=0)
        if layout not in LAYOUTS:
            raise ConfigError(f"layout must be one of {', '.join(LAYOUTS)}, got {layout!r}")
        tile_demand = check_tile_demand(tile_demand)
        if tile_demand and layout != "tiled":
            raise ConfigError("tile_demand sets each tiled copy's demand: it needs layout 'tiled'")
        config = from_mapping(EnvConfig, {"backend": "sumo", **options})
        if config.backend != "sumo":
            raise ConfigError(f"egos > 1 needs the sumo backend (backend {config.backend!r} has one controlled vehicle)")
        if config.sumo_gui:
            raise ConfigError("egos > 1 cannot run in sumo-gui (it follows one vehicle): sumo_gui=False")
        self.layout = layout
        self.scenario_name = config.scenario.name
        wanted = config.scenario.ego  # the scenario's own ego routes (a tiled copy keeps them)
        if layout == "tiled":
            if egos > MAX_COPIES:
                raise ConfigError(f"egos={egos} tiled copies: at most {MAX_COPIES} copies of a network in one simulation")
            config = replace(config, scenario=_tiled(config.scenario, max(egos, 1)))
        self.config = config
        self.tile_demand = tile_demand
        self.backend = SumoBackend(config, config.scenario, tile_demand=tile_demand)
        entries = {entry for entry, _exit in self.backend.ego_pairs}
        try:
            limit = MAX_COPIES if layout == "tiled" else EGOS_PER_ENTRY * len(entries)
            self.egos = check_egos(egos, limit, minimum=0)
        except ConfigError:
            self.backend.close()
            raise
        self._pairs = [self.backend.ego_pairs] * self.egos  # the routes each slot's vehicles drive
        self._references = [self.backend.reference_point] * self.egos
        if layout == "tiled":  # slot k drives copy k: its routes, its roundabout's centre
            from sumo_env.backends.sumo.network import TILE_PREFIX

            for k in range(self.egos):
                prefix = TILE_PREFIX.format(k)
                self._pairs[k] = [
                    (a, b)
                    for a, b in self.backend.ego_pairs
                    if a.startswith(prefix)
                    and b.startswith(prefix)
                    and (not wanted.entries or a[len(prefix) :] in wanted.entries)
                    and (not wanted.exits or b[len(prefix) :] in wanted.exits)
                ]
                if not self._pairs[k]:
                    self.backend.close()
                    raise ConfigError(f"scenario {self.scenario_name}: copy {k} has none of the scenario's ego routes")
                rings = [r for r in self.backend.network.rings if r.nodes[0].startswith(prefix)]
                self._references[k] = rings[0].centre if rings else self.backend.reference_point
        self.scenario = self.backend.scenario
        self.observation_space = observation.observation_space(config)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        max_time = config.max_episode_time if config.max_episode_time is not None else self.scenario.episode.max_time
        self.tasks = [EpisodeTask(config, max_time) for _ in range(self.egos)]
        self.slots = [Slot(f"av{i}.0") for i in range(self.egos)]
        self._episodes = [0] * self.egos
        self._rng = np.random.default_rng()
        self._started = False
        self._closed = False

    # ------------------------------------------------------------------ episodes
    @property
    def running(self) -> list[int]:
        """The slots whose episode is under way (they act at the next :meth:`step`); the others are idle."""
        return [i for i, task in enumerate(self.tasks) if task.running]

    def reset(self, seed: int | None = None) -> dict[int, SlotStart]:
        """Restart the traffic (SUMO seeded with ``seed``; unseeded: a training seed drawn at random) and begin an
        episode in every slot; returns each slot's start."""
        self._check_open()
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
            raise ConfigError(f"seed must be a whole number >= 0, got {seed!r}")
        if seed is None:
            seed = int(np.random.default_rng().integers(UNSEEDED_SEED_LIMIT))
        self._rng = np.random.default_rng(seed)
        self.backend.start_slots(int(seed))
        self._started = True
        for i, slot in enumerate(self.slots):
            slot.last, slot.waiting_since = None, None
            self.tasks[i] = EpisodeTask(self.config, self.tasks[i].max_time)
            self._spawn(i)
        starts: dict[int, SlotStart] = {}
        for _ in range(round(RESET_WAIT / self.config.control_period)):
            starts.update(self._advance({})[1])
            if len(starts) == self.egos:
                return dict(sorted(starts.items()))
        raise UsageError(f"scenario {self.scenario.name}: {self.egos} vehicles did not all enter within {RESET_WAIT:g} s")

    def step(self, actions: dict[int, np.ndarray] | np.ndarray) -> tuple[dict[int, SlotStep], dict[int, SlotStart]]:
        """One control period: ``actions`` of the running slots (a mapping slot -> action, or an array with a row per
        slot, idle rows ignored). Returns (the step of every slot that acted, the start of every slot whose new
        vehicle entered); an idle slot that stays idle appears in neither."""
        self._check_open()
        if not self._started:
            raise UsageError("step() before reset(): call reset()")
        running = self.running
        if isinstance(actions, dict):
            missing = sorted(set(running) - set(actions))
            if missing:
                raise UsageError(f"no action for running slot(s) {missing}")
            chosen = {i: actions[i] for i in running}
        else:
            rows = np.asarray(actions)
            if rows.ndim != 2 or rows.shape[0] != self.egos:
                raise UsageError(f"actions must have one row per slot, shape ({self.egos}, 2), got {rows.shape}")
            chosen = {i: rows[i] for i in running}
        applied = {i: action_map.validate(a) for i, a in chosen.items()}
        return self._advance(applied)

    def _advance(self, applied: dict[int, np.ndarray]) -> tuple[dict[int, SlotStep], dict[int, SlotStart]]:
        commands = {self.slots[i]: self.tasks[i].command(a) for i, a in applied.items()}
        waiting = [slot for slot in self.slots if slot.waiting_since is not None]
        frames, began = self.backend.step_slots(commands, waiting)
        steps: dict[int, SlotStep] = {}
        for i, action in applied.items():
            frame = frames[self.slots[i]]
            reward, terminated, truncated, info = self.tasks[i].score(frame, action)
            info["slot"] = i
            steps[i] = SlotStep(self._observe(frame, i), reward, terminated, truncated, info)
            if terminated or truncated:
                self.backend.end_slot(self.slots[i])
                self._next_vehicle(i)
        starts: dict[int, SlotStart] = {}
        for slot in began:
            i = self.slots.index(slot)
            info = self.tasks[i].begin(slot.last)
            info.update(slot.episode)
            info["slot"] = i
            starts[i] = SlotStart(self._observe(slot.last, i), info)
        for i, slot in enumerate(self.slots):
            if slot.waiting_since is not None and self.backend.waited(slot) >= SPAWN_WAIT:
                self.backend.withdraw(slot)
                self._next_vehicle(i)
        return steps, starts

    def _next_vehicle(self, i: int) -> None:
        self._episodes[i] += 1
        self.slots[i].vid = f"av{i}.{self._episodes[i]}"
        self._spawn(i)

    def _spawn(self, i: int) -> None:
        pairs = self._pairs[i]
        self.backend.spawn(self.slots[i], pairs[int(self._rng.integers(len(pairs)))])

    def _observe(self, frame: Any, i: int) -> np.ndarray:
        return observation.observe(frame, self.config, self._references[i])

    # ------------------------------------------------------------------ life cycle
    def _check_open(self) -> None:
        if self._closed:
            raise UsageError("the simulation is closed: make a new one")

    def close(self) -> None:
        if not self._closed:
            self.backend.close()
            self._closed = True

    def __enter__(self) -> MultiEgoSim:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
