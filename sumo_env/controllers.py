"""Scripted drivers: the baselines every comparison needs, and the demonstrators of the warm start.

They expose SB3's ``predict(obs, deterministic=True) -> (action, None)``, so evaluation
code treats them like trained models, and read the observation as
:mod:`sumo_env.observation` documents it (``coordinates="ego"``).

=======================  ==========================================================  ==========
name                     what it does                                                privileged
=======================  ==========================================================  ==========
``standstill``           always full brake: never moves (scores 0 on the driving     no
                         score, 0.86 on the paper's Table III total)
``lane-follower``        keeps the route lane's centre at 7 m/s, a time gap to the   no
                         car ahead, yields to converging traffic
``lane-follower-tuned``  the same at 11 m/s (its best speed on the SUMO roundabout)  no
``map-limit``            the lane follower at the limit of the lane it is on and     no: reads the limits from
                         slowing ahead of a slower next lane, read from the          the extended observation
                         extended observation (road signs, the map)                  (road signs, the map)
``no-yield``             adversarial: car-following at the map's limits, never       no
                         gives way (tests that the score punishes it)
``late-yield``           adversarial: as map-limit, but gives way only to a car      no
                         under 1.5 s from crossing its path
``speed-limit``          the lane follower at each lane's speed limit, slowing       yes: reads the limits,
                         ahead of a slower next lane                                 which Table I lacks
``sumo-driver``          SUMO's own car-following and right-of-way model drives the  yes: all of SUMO's
                         ego on its route (SUMO only; the human reference)           state
``reckless``             full throttle, no steering (tests)                          no
=======================  ==========================================================  ==========

``map-limit``, ``no-yield`` and ``late-yield`` need ``observation="extended"`` (their
:func:`env_options_for`); the others read Table I only, and any observation that has it.
The lane followers drive in the env's ``steering_mode`` "lateral" or "offset" and its
``throttle_mode`` "acceleration" or "acceleration-capped" (:data:`STEERING_MODES`,
:data:`THROTTLE_MODES`), so a clone of one can be fine-tuned in a learned driver's modes.

A privileged driver reads the env itself (its last :class:`~sumo_env.frame.Frame`), so it
is a reference to compare with, never a result a policy acting from the observation could
be expected to match by imitation alone.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sumo_env import action as action_map
from sumo_env import backends
from sumo_env.action import limit_speed
from sumo_env.config import EnvConfig
from sumo_env.errors import ConfigError
from sumo_env.observation import first_neighbour_row, has_context_row

VEHICLE_LENGTH = 5.0
#: The action modes the scripted drivers send (:class:`sumo_env.config.EnvConfig`): in ``steering_mode="offset"`` a
#: lane follower's steering is the offset its lateral speed reaches in :data:`sumo_env.action.OFFSET_TIME` (the lane's
#: centre: its centering time is that time); under ``throttle_mode="acceleration-capped"`` it sends the acceleration
#: it would send without the cap (the env caps it at the look-ahead speed, which the map-limit drivers never exceed
#: by more than their tracking: their plan brakes at the cap's own 2 m/s^2).
STEERING_MODES = ("lateral", "offset")
THROTTLE_MODES = ("acceleration", "acceleration-capped")


class LaneFollower:
    """Follow the centre of the route's lane at a moderate speed, braking for what is ahead.

    Steering: a lateral speed proportional to ``lane_distance`` (back to the lane that
    continues the route in ``centering_time`` seconds). Throttle: track ``target_speed``,
    capped by a constant-time-gap rule on the nearest vehicle in a corridor ahead and by
    a time-to-collision check on vehicles converging on the ego's path (the ring traffic
    an entering car must yield to).
    """

    privileged = False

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
        if config.steering_mode not in STEERING_MODES:
            raise ConfigError(
                "the scripted drivers steer with lateral speeds or target offsets (steering_mode 'lateral' or "
                f"'offset'), got {config.steering_mode!r}"
            )
        if config.throttle_mode not in THROTTLE_MODES:
            raise ConfigError(
                "the scripted drivers send accelerations (throttle_mode 'acceleration' or 'acceleration-capped'), got "
                f"{config.throttle_mode!r}"
            )
        self.config = config
        self.lane_width = lane_width if lane_width is not None else backends.get(config.backend).lane_width
        self.target_speed = target_speed
        self.time_gap = time_gap
        self.centering_time = centering_time
        self.corridor = corridor
        self.yield_time = yield_time
        #: The extended observation's context row sits between the ego row and the neighbours.
        self.first_row = first_neighbour_row(config)

    def desired_speed(self, obs: np.ndarray) -> float:
        pos, spd = self.config.position_scale, self.config.speed_scale
        speed = float(obs[0, 3]) * spd
        desired = self.target_speed
        for row in obs[self.first_row :]:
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
        if self.config.steering_mode == "offset":
            steering = action_map.offset_steering_for(lateral_speed, offset, self.lane_width)
        else:
            steering = action_map.steering_for(lateral_speed)
        act = np.array([action_map.throttle_for(accel), steering], dtype=np.float32)
        return act, None


class SpeedLimitDriver(LaneFollower):
    """The lane follower at the speed limit of its lane, braking at :data:`COMFORT_DECEL` ahead of a slower next
    lane (privileged: it reads the limits, which Table I lacks, from the env's frame)."""

    privileged = True
    #: Deceleration (m/s^2) it plans with to reach a lower limit at the start of the next lane.
    COMFORT_DECEL = 2.0

    def __init__(self, config: EnvConfig, env: Any):
        super().__init__(config)
        self.env = env

    def desired_speed(self, obs: np.ndarray) -> float:
        frame = self.env.unwrapped.last_frame
        if frame is not None:
            ego = frame.ego
            self.target_speed = limit_speed(ego.speed_limit, ego.next_speed_limit, ego.lane_end_distance, self.COMFORT_DECEL)
        return super().desired_speed(obs)


class MapLimitDriver(LaneFollower):
    """The lane follower at the limit of the lane it is on, slowing ahead of a slower next lane, with every figure
    read from the extended observation's context row (the limits of road signs and the map, and the distance to the
    lane's end): the honest, non-privileged counterpart of :class:`SpeedLimitDriver`."""

    privileged = False
    env_options = {"observation": "extended"}
    COMFORT_DECEL = 2.0

    def __init__(self, config: EnvConfig, yield_time: float = 3.0):
        if not has_context_row(config):
            raise ConfigError(
                f"{type(self).__name__} reads the extended observation's context row: make the env with "
                "observation='extended' (or 'conflict', 'following')"
            )
        super().__init__(config, yield_time=yield_time)

    def desired_speed(self, obs: np.ndarray) -> float:
        context = obs[1]
        spd, pos = self.config.speed_scale, self.config.position_scale
        self.target_speed = limit_speed(
            float(context[1]) * spd, float(context[2]) * spd, float(context[3]) * pos, self.COMFORT_DECEL
        )
        return super().desired_speed(obs)


class NoYieldDriver(MapLimitDriver):
    """Adversarial: car-following at the map's limits that never gives way to converging traffic (a ring car)."""

    def __init__(self, config: EnvConfig):
        super().__init__(config, yield_time=0.0)


class LateYieldDriver(MapLimitDriver):
    """Adversarial: the map-limit driver that gives way only to a car under :data:`LATE_YIELD_TIME` s from its path."""

    LATE_YIELD_TIME = 1.5

    def __init__(self, config: EnvConfig):
        super().__init__(config, yield_time=self.LATE_YIELD_TIME)


class _Constant:
    """A driver that always sends the same action."""

    privileged = False
    action = (0.0, 0.0)

    def predict(
        self, obs: np.ndarray, state: Any = None, episode_start: Any = None, deterministic: bool = True
    ) -> tuple[np.ndarray, None]:
        obs = np.asarray(obs)
        shape = (obs.shape[0], 2) if obs.ndim == 3 else (2,)
        return np.broadcast_to(np.asarray(self.action, dtype=np.float32), shape).copy(), None


class Standstill(_Constant):
    """Full brake, always: the car never moves (the trivial baseline that games Table III)."""

    action = (-1.0, 0.0)


class Reckless(_Constant):
    """Full throttle, no steering: with SUMO's safety off it ends in a collision."""

    action = (1.0, 0.0)


class SimulatorDriver(_Constant):
    """SUMO's own driver model drives the ego (the env's ``autopilot``); the actions sent are ignored."""

    privileged = True
    env_options = {"autopilot": True}


CONTROLLERS: dict[str, Any] = {
    "standstill": Standstill,
    "lane-follower": LaneFollower,
    "lane-follower-tuned": LaneFollower,
    "map-limit": MapLimitDriver,
    "no-yield": NoYieldDriver,
    "late-yield": LateYieldDriver,
    "speed-limit": SpeedLimitDriver,
    "sumo-driver": SimulatorDriver,
    "reckless": Reckless,
}
#: The baselines of ``evaluate --baselines``, in table order: trivial, honest, adversarial (written to exploit the
#: score: they must rank below the honest ones), privileged.
BASELINES = (
    "standstill",
    "lane-follower",
    "lane-follower-tuned",
    "map-limit",
    "no-yield",
    "late-yield",
    "speed-limit",
    "sumo-driver",
)
#: The baselines written to exploit the score (never giving way, giving way at the last moment).
ADVERSARIAL = ("no-yield", "late-yield")
#: The lane follower's speed in "lane-follower-tuned" (m/s): the best of 6-12 m/s by driving score on 100
#: validation episodes of the SUMO roundabout (python -m tools.tune_lane_follower; docs/results.md).
TUNED_SPEED = 11.0


def env_options_for(name: str) -> dict[str, Any]:
    """Env options a controller needs (``sumo-driver``: ``autopilot=True``)."""
    return dict(getattr(CONTROLLERS.get(name), "env_options", {}))


def is_privileged(name: str) -> bool:
    return bool(getattr(CONTROLLERS[name], "privileged", False))


def make_controller(name: str, env: Any) -> Any:
    """A scripted controller by name (:data:`CONTROLLERS`) for the gymnasium ``env`` it will drive."""
    if name not in CONTROLLERS:
        raise ConfigError(f"unknown controller {name!r}; known: {', '.join(CONTROLLERS)}")
    config: EnvConfig = env.unwrapped.config
    if name == "lane-follower":
        return LaneFollower(config)
    if name == "lane-follower-tuned":
        return LaneFollower(config, target_speed=TUNED_SPEED)
    if name == "speed-limit":
        return SpeedLimitDriver(config, env)
    if name == "sumo-driver" and not config.autopilot:
        raise ConfigError("controller 'sumo-driver' needs an env made with autopilot=True (SUMO drives the ego)")
    if name in ("map-limit", "no-yield", "late-yield"):
        return CONTROLLERS[name](config)
    return CONTROLLERS[name]()
