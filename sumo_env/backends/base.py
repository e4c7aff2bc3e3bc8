"""The protocol every simulator backend implements; the env talks to nothing else."""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from sumo_env.action import Command
from sumo_env.frame import Frame, RoadGeometry
from sumo_env.scenarios import Scenario

#: A lane that cannot continue the route ends the episode this many seconds before its end (both backends).
WRONG_LANE_HORIZON = 1.0


class Backend(Protocol):
    """A simulator seen through frames.

    ``reset`` starts an episode (re-seeding the simulator when ``seed`` is given, else
    drawing what it needs from ``rng``) and ``step`` applies one control period's
    command. Both return the resulting :class:`Frame`. Resets restore warmed-up traffic
    from a :class:`~sumo_env.backends.pool.StatePool`.
    """

    #: Origin of the ego's observed position (e.g. the roundabout centre), world metres.
    reference_point: tuple[float, float]
    #: The scenario this backend runs.
    scenario: Scenario

    def reset(self, seed: int | None, rng: np.random.Generator, route: tuple[str, str] | None = None) -> Frame:
        """Start an episode; ``route`` = (entry, exit) fixes the ego's route."""
        ...

    def step(self, command: Command) -> Frame: ...

    def episode_info(self) -> dict[str, Any]:
        """Backend facts about the current episode for ``info`` (route, entry, exit...)."""
        ...

    def vehicle_count(self) -> int:
        """Vehicles in the simulation now, the controlled ones included (0 before the first reset)."""
        ...

    def road_geometry(self) -> RoadGeometry:
        """The network (world metres), for trajectory plots."""
        ...

    def render(self, size: int, view_radius: float) -> np.ndarray:
        """An RGB image (``size`` x ``size`` x 3, uint8) of the road within ``view_radius`` metres of the ego."""
        ...

    def show(self, size: int, view_radius: float) -> None:
        """Human mode, after every reset and step: refresh the simulator's window (a no-op where it follows by itself)."""
        ...

    def close(self) -> None: ...
