"""Images of a highway-env road, drawn by highway-env's own renderer."""

from __future__ import annotations

import os
import types
from typing import Any

import numpy as np
from highway_env.road.road import Road

from sumo_env.backends.highway.road import lanes_of, mirrored, polyline
from sumo_env.frame import RoadGeometry


class Viewer:
    """highway-env's EnvViewer, centred on the ego: offscreen, or in its pygame window (``window=True``)."""

    def __init__(self, size: int, view_radius: float, dt: float, window: bool):
        if not window:
            os.environ.setdefault("SDL_VIDEODRIVER", "offscreen")  # no display needed; "dummy" disables drawing
        from highway_env.envs.common.graphics import EnvViewer

        config = {
            "offscreen_rendering": not window,
            "screen_width": size,
            "screen_height": size,
            "scaling": size / (2.0 * view_radius),
            "centering_position": [0.5, 0.5],
            "render_agent": False,
            "simulation_frequency": round(1.0 / dt),
            "real_time_rendering": False,
        }
        self._env = types.SimpleNamespace(road=None, vehicle=None, config=config, observation_type=None)
        self._viewer = EnvViewer(self._env, config)

    def draw(self, road: Road, ego: Any) -> np.ndarray:
        """An RGB image in highway-env's screen coordinates (its y axis down), as highway-env shows it."""
        self._env.road, self._env.vehicle = road, ego
        self._viewer.display()
        return self._viewer.get_image()

    def close(self) -> None:
        self._viewer.close()


def road_geometry(road: Road) -> RoadGeometry:
    """Every lane's centre line in the frames' world coordinates (y up), for plots."""
    return RoadGeometry(lanes=[(mirrored(polyline(lane)), float(lane.width_at(0.0))) for lane in lanes_of(road)])
