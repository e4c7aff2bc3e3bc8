"""The saved-state pool both backends reset from, written once.

A seeded reset restarts the simulator with the seed, simulates the scenario's warm-up and
keeps :data:`STATE_POOL_SIZE` traffic states, :data:`STATE_POOL_SPACING` simulated seconds
apart. Every reset then loads one of them, drawn by the env's seeded generator (a few ms,
no restart). Every :data:`POOL_REFRESH_EVERY` unseeded resets the newest state is simulated
on and kept in place of the oldest, so the traffic keeps evolving over training instead of
cycling through the states of one warm-up (which a policy can memorise, then fail on fresh
traffic).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

#: Traffic states kept after the warm-up, and simulated seconds between them.
STATE_POOL_SIZE = 4
STATE_POOL_SPACING = 5.0
#: Every this many unseeded resets the pool moves on (the newest state simulated on, over the oldest).
POOL_REFRESH_EVERY = 4
#: Simulator seeds are below this (SUMO's seed is a signed 32-bit integer).
MAX_SIMULATOR_SEED = 2**31 - 1
#: An unseeded first reset draws its simulator seed below this: the training range of the seed partition
#: (``agents.seeds.TRAIN_SEED_LIMIT``, tested equal), so an unseeded env never meets a test episode.
UNSEEDED_SEED_LIMIT = 1_000_000


class PoolHost(Protocol):
    """What a backend lends the pool: one working traffic state it can restart, advance, keep and restore."""

    def restart(self, seed: int) -> None:
        """Restart the simulator (its random generator seeded with ``seed``) with an empty road."""
        ...

    def simulate(self, seconds: float) -> None:
        """Advance the working state by ``seconds`` of human traffic."""
        ...

    def save(self, slot: int) -> None:
        """Keep the working state in ``slot``."""
        ...

    def load(self, slot: int) -> None:
        """Make the state kept in ``slot`` the working state (the slot keeps its copy)."""
        ...


class StatePool:
    """The pool of warmed-up traffic states of one backend (module docstring)."""

    def __init__(self, host: PoolHost, warmup: float, size: int = STATE_POOL_SIZE, spacing: float = STATE_POOL_SPACING):
        self.host = host
        self.warmup = warmup
        self.size = size
        self.spacing = spacing
        self.seed: int | None = None
        """The simulator seed of the last restart (None before the first reset)."""
        self._newest = size - 1
        self._unseeded_resets = 0

    def begin_episode(self, seed: int | None, rng: np.random.Generator) -> None:
        """Load the traffic state an episode starts from (re-warming on a seed or at the first reset)."""
        if self.seed is None or seed is not None:
            self._fill(int(seed) if seed is not None else int(rng.integers(UNSEEDED_SEED_LIMIT)))
        else:
            self._unseeded_resets += 1
            if self._unseeded_resets % POOL_REFRESH_EVERY == 0:
                self._advance()
        self.host.load(int(rng.integers(self.size)))

    def _fill(self, seed: int) -> None:
        self.host.restart(seed)
        self.seed = seed
        self.host.simulate(self.warmup)
        for slot in range(self.size):
            if slot:
                self.host.simulate(self.spacing)
            self.host.save(slot)
        self._newest = self.size - 1
        self._unseeded_resets = 0

    def _advance(self) -> None:
        """Simulate the newest state on by the spacing and keep it over the oldest."""
        self.host.load(self._newest)
        self.host.simulate(self.spacing)
        self._newest = (self._newest + 1) % self.size
        self.host.save(self._newest)
