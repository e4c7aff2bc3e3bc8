"""The protocol every simulator backend implements; the env talks to nothing else."""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from sumo_env.action import Command
from sumo_env.frame import Frame
from sumo_env.render import RoadGeometry, VehicleBox
from sumo_env.scenarios import Scenario

# What every backend does the same way, so that both simulators give comparable episodes.
#: Traffic states kept after the warm-up, and simulated seconds between them.
STATE_POOL_SIZE = 4
STATE_POOL_SPACING = 5.0
#: Every this many unseeded resets the pool moves on (the newest state simulated on, over the oldest).
POOL_REFRESH_EVERY = 4
#: A lane that cannot continue the route ends the episode this many seconds before its end.
WRONG_LANE_HORIZON = 1.0


class Backend(Protocol):
    """A simulator seen through frames.

    ``reset`` starts an episode (re-seeding the simulator when ``seed`` is given, else
    drawing what it needs from ``rng``) and ``step`` applies one control period's
    command. Both return the resulting :class:`Frame`.
    """

    #: Origin of the ego's observed position (e.g. the roundabout centre), world metres.
    reference_point: tuple[float, float]
    #: The scenario's metadata (episode length, demand) as this backend runs it.
    scenario: Scenario

    def reset(self, seed: int | None, rng: np.random.Generator, route: tuple[str, str] | None = None) -> Frame:
        """Start an episode; ``route`` = (entry, exit) fixes the ego's route."""
        ...

    def step(self, command: Command) -> Frame: ...

    def episode_info(self) -> dict[str, Any]:
        """Backend facts about the current episode for ``info`` (route, entry, exit...)."""
        ...

    def road_geometry(self) -> RoadGeometry:
        """The network to draw (world metres), for rgb_array rendering."""
        ...

    def vehicle_boxes(self) -> list[VehicleBox]:
        """Every vehicle now, the ego flagged, for rgb_array rendering."""
        ...

    def target_shape(self) -> np.ndarray | None:
        """A polyline of the ego's target exit, for rendering."""
        ...

    def close(self) -> None: ...
