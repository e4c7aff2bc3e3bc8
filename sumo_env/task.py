"""One controlled vehicle's episode as the env scores it: termination, truncation, the paper's reward, the info.

The single-ego env (:class:`sumo_env.env.DrivingEnv`) runs one :class:`EpisodeTask`; a simulation with many
automated vehicles (:mod:`sumo_env.multi`) runs one per slot, so both score a step the same way.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from sumo_env import action as action_map
from sumo_env import reward
from sumo_env.config import EnvConfig
from sumo_env.frame import Frame, collision_at_fault, leader, right_of_way_violation


class EpisodeTask:
    """The per-episode bookkeeping of one vehicle: the previous action (comfort), the route share driven before the
    step (progress shaping), the termination rule and the reward call (dm_control's Task is the model)."""

    def __init__(self, config: EnvConfig, max_time: float):
        self.config = config
        self.max_time = max_time
        self._previous_action: np.ndarray | None = None
        self._frame: Frame | None = None
        self._commanded: float | None = None  # the acceleration of the last command (any throttle_mode but the default)

    @property
    def running(self) -> bool:
        """Whether an episode is under way (begun and not ended)."""
        return self._frame is not None

    def begin(self, frame: Frame) -> dict[str, Any]:
        """A new episode starts at ``frame``; returns its reset info (the backend adds its episode facts)."""
        self._frame = frame
        self._previous_action = None
        self._commanded = None
        return step_info(frame, None, None)

    def command(self, applied: np.ndarray) -> action_map.Command:
        """The physical command of the (validated) action ``applied`` in the episode's state: in
        ``steering_mode="offset"`` the steering is a target offset from the lane the ego is on now; in
        ``throttle_mode="target"`` the throttle a target speed, a share of that lane's limit (``"target-ahead"``: of
        the speed the road allows looking ahead to the next lane's limit); in ``"acceleration-capped"`` an
        acceleration that never takes the ego past the look-ahead speed (what ``"target-ahead"``'s +1 tracks)."""
        config, frame = self.config, self._frame
        if config.steering_mode == "offset" and frame is not None:
            command = action_map.offset_command(applied, frame.ego.lane_offset, frame.ego.lane_width)
        else:
            command = action_map.to_command(applied)
        if config.throttle_mode != "acceleration" and frame is not None:
            ego = frame.ego
            limit = ego.speed_limit
            if config.throttle_mode != "target" and math.isfinite(limit) and limit > 0:  # looking ahead
                limit = action_map.limit_speed(limit, ego.next_speed_limit, ego.lane_end_distance, action_map.AHEAD_DECEL)
            capped = config.throttle_mode == "acceleration-capped"
            target = action_map.target_speed_command(
                command,
                1.0 if capped else float(applied[0]),
                ego.speed,
                limit,
                config.max_speed,
                config.control_period,
                config.target_speed_time,
            )
            if capped:  # the policy's acceleration, never past the speed the road allows looking ahead
                target = dataclasses.replace(command, acceleration=min(command.acceleration, target.acceleration))
            command = target
            self._commanded = command.acceleration
        return command

    def score(self, frame: Frame, applied: np.ndarray) -> tuple[float, bool, bool, dict[str, Any]]:
        """(reward, terminated, truncated, info) of the step that took the episode to ``frame`` with the (validated)
        action ``applied``."""
        if self.config.autopilot:  # the simulator drove: score the throttle its driving amounts to (comfort)
            applied = np.array([action_map.throttle_for(frame.ego.acceleration), 0.0])
        action = applied
        if self._commanded is not None and not self.config.autopilot:  # a target speed: comfort reads the throttle
            applied = np.array([action_map.throttle_for(self._commanded), applied[1]])  # of the acceleration commanded
        previous = applied if self._previous_action is None else self._previous_action
        change = (abs(applied[0] - previous[0]), abs(applied[1] - previous[1]))
        self._previous_action = applied
        vsp = reward.vehicle_specific_power(frame.ego.speed, frame.ego.acceleration)
        terminated = frame.collided or frame.arrived or frame.wrong_lane or frame.off_road
        truncated = not terminated and (frame.teleported or frame.time >= self.max_time - 1e-9)
        before = self._frame
        share = before.progress / before.route_length if before is not None and before.route_length > 0 else 0.0
        terms = reward.rewards(
            frame, change, vsp, self.config.reward, self.config.max_speed, share, terminated or truncated, truncated
        )
        info = step_info(frame, terms, vsp)
        info["action"] = action
        self._frame = None if (terminated or truncated) else frame
        return float(terms["total"]), bool(terminated), bool(truncated), info


def step_info(frame: Frame, terms: dict[str, float] | None, vsp: float | None) -> dict[str, Any]:
    """The ``info`` of a step (or, without ``terms``, of a reset) at ``frame``: documented in
    :class:`sumo_env.env.DrivingEnv`."""
    ego = frame.ego
    ahead = leader(frame)
    return {
        "rewards": terms or {},
        "ttc": frame.ttc,
        "lane_offset": ego.lane_offset,
        "lane_width": ego.lane_width,
        "heading_error": ego.lane_heading_difference,
        "leader_gap": ahead[0] if ahead is not None else None,
        "leader_speed": ahead[1] if ahead is not None else None,
        "speed": ego.speed,
        "speed_limit": ego.speed_limit,
        "acceleration": ego.acceleration,
        "vsp": vsp if vsp is not None else 0.0,
        "collided": frame.collided,
        "collision_at_fault": collision_at_fault(frame),
        "right_of_way_violation": right_of_way_violation(frame),
        "right_of_way_gap": frame.right_of_way_gap,
        "arrived": frame.arrived,
        "wrong_lane": frame.wrong_lane,
        "off_road": frame.off_road,
        "teleported": frame.teleported,
        "time": frame.time,
        "progress": frame.progress,
        "route_length": frame.route_length,
        "x": ego.x,
        "y": ego.y,
        "is_success": bool(frame.arrived and not frame.collided),
    }
