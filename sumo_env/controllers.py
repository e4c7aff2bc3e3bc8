"""Scripted drivers that act from observations alone, so they run on every backend.

They expose SB3's ``predict(obs, deterministic=True) -> (action, None)``, so evaluation
code treats them like trained models. Both read the observation as
:mod:`sumo_env.observation` documents it and need ``coordinates="ego"``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sumo_env import action as action_map
from sumo_env.config import EnvConfig
from sumo_env.errors import ConfigError

#: Lane widths the scripted drivers assume to turn ``lane_distance`` (lane widths) back into metres: the
#: observation has no lane width; SUMO's networks here are built with 3.5 m lanes, highway-env's are 4 m.
LANE_WIDTHS = {"sumo": 3.5, "highway": 4.0}
VEHICLE_LENGTH = 5.0


class LaneFollower:
    """Follow the centre of the route's lane at a moderate speed, braking for what is ahead.

    Steering: a lateral speed proportional to ``lane_distance`` (back to the lane that
    continues the route in ``centering_time`` seconds). Throttle: track ``target_speed``,
    capped by a constant-time-gap rule on the nearest vehicle in a corridor ahead and by
    a time-to-collision check on vehicles converging on the ego's path (the ring traffic
    an entering car must yield to).
    """

    def __init__(
        self,
        config: EnvConfig,
        target_speed: float = 7.0,
        time_gap: float = 1.5,
        centering_time: float = 1.0,
        corridor: float = 2.5,
        yield_time: float = 3.0,
        lane_width: float | None = None,
    ):
        if config.coordinates != "ego":
            raise ConfigError(f"LaneFollower needs coordinates='ego', got {config.coordinates!r}")
        self.config = config
        self.lane_width = lane_width if lane_width is not None else LANE_WIDTHS[config.backend]
        self.target_speed = target_speed
        self.time_gap = time_gap
        self.centering_time = centering_time
        self.corridor = corridor
        self.yield_time = yield_time

    def desired_speed(self, obs: np.ndarray) -> float:
        pos, spd = self.config.position_scale, self.config.speed_scale
        speed = float(obs[0, 3]) * spd
        desired = self.target_speed
        for row in obs[1:]:
            if row[0] < 0.5:
                continue
            dx, dy = row[1] * pos, row[2] * pos
            dvx, dvy = row[3] * spd, row[4] * spd
            if dx <= 0:
                continue
            gap = dx - VEHICLE_LENGTH
            if abs(dy) < self.corridor:
                # car-following: keep a time gap to the vehicle ahead (its absolute speed is speed + dvx)
                leader_speed = max(0.0, speed + dvx)
                desired = min(desired, max(0.0, (gap - 2.0) / self.time_gap), leader_speed + max(0.0, gap - 4.0) / 2)
            elif dvy * dy < 0 and gap < 25.0:
                # a vehicle converging laterally on our path: yield if it gets there soon
                t_cross = abs(dy) / max(abs(dvy), 1e-3)
                if t_cross < self.yield_time:
                    desired = min(desired, max(0.0, gap - 6.0) / 4.0)
        return desired

    def predict(
        self, obs: np.ndarray, state: Any = None, episode_start: Any = None, deterministic: bool = True
    ) -> tuple[np.ndarray, None]:
        obs = np.asarray(obs)
        if obs.ndim == 3:  # a vectorised batch
            return np.stack([self.predict(o)[0] for o in obs]), None
        speed = float(obs[0, 3]) * self.config.speed_scale
        accel = (self.desired_speed(obs) - speed) / max(self.config.control_period, 0.5)
        offset = float(obs[0, 6]) * self.lane_width
        lateral_speed = -offset / self.centering_time
        act = np.array([action_map.throttle_for(accel), action_map.steering_for(lateral_speed)], dtype=np.float32)
        return act, None


class Reckless:
    """Full throttle, no steering: with SUMO's safety off it ends in a collision."""

    def predict(
        self, obs: np.ndarray, state: Any = None, episode_start: Any = None, deterministic: bool = True
    ) -> tuple[np.ndarray, None]:
        obs = np.asarray(obs)
        shape = (obs.shape[0], 2) if obs.ndim == 3 else (2,)
        act = np.zeros(shape, dtype=np.float32)
        act[..., 0] = 1.0
        return act, None


CONTROLLERS = {"lane-follower": LaneFollower, "reckless": Reckless}


def make_controller(name: str, config: EnvConfig) -> Any:
    """A scripted controller by name (``lane-follower`` or ``reckless``)."""
    if name not in CONTROLLERS:
        raise ConfigError(f"unknown controller {name!r}; known: {', '.join(CONTROLLERS)}")
    cls = CONTROLLERS[name]
    return cls(config) if cls is LaneFollower else cls()
