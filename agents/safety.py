"""An optional safety layer: an action inspector between the policy and the car.

In the manner of the action inspector of the roundabout DQN study arXiv 2408.08242 (an
unsafe action is replaced before it reaches the car): before an action is sent, the layer
predicts, from the
observation alone, the time to collision it would lead to over the next
:data:`HORIZON` seconds, and when that falls under :data:`INTERVENTION_TTC` it replaces the
throttle by the strongest one among :data:`FALLBACKS` that is safe (full braking if none
is). The steering is kept.

The prediction: every observed vehicle (its relative position and velocity in the ego's
heading frame, ``coordinates="ego"``) keeps its velocity; the ego moves with the
acceleration the throttle asks for (the speed clamped at 0) along an arc of the curvature
it drove over the last step (from the change of its observed position: on a ring the ego
turns at up to 0.7 rad/s, and a straight-line prediction in its rotating frame misses the
car ahead around the curve). A vehicle is a conflict when, within the horizon, the two are
predicted closer than :data:`LONGITUDINAL_CLEARANCE` along the ego's predicted heading and
:data:`LATERAL_CLEARANCE` across it. The layer reads nothing the policy does not see (two
consecutive observations), so a shielded policy still acts from the observation only.

It is part of the policy, off by default, and every result is reported with and without
it; ``info["safety_interventions"]`` counts the replaced actions of the episode so far.

Trained with the layer in the loop, a policy learns that its unsafe actions are harmless (the
layer brakes for it) and comes to rely on it; :class:`InterventionCost` (``safety_penalty`` in a
run config) charges each replaced action in the training reward, as shielded RL punishes the
actions its shield corrects, so that the policy learns to drive safely by itself.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from sumo_env import action as action_map
from sumo_env.errors import ConfigError
from sumo_env.observation import first_neighbour_row

#: Seconds ahead the inspector predicts.
HORIZON = 3.0
#: Prediction time step (s).
DT = 0.25
#: An action whose predicted TTC is below this (s) is replaced.
INTERVENTION_TTC = 2.0
#: A conflict: closer than this along the ego's heading (m, between reference points: one car length and a margin) ...
LONGITUDINAL_CLEARANCE = 6.0
#: ... and than this across it (m: two half widths and a margin).
LATERAL_CLEARANCE = 2.2
#: Throttles tried in place of an unsafe one, strongest first.
FALLBACKS = (0.0, -0.25, -0.5, -1.0)


def settings() -> dict[str, Any]:
    """The inspector's constants, recorded with every evaluation that uses it."""
    return {
        "horizon_s": HORIZON,
        "ttc_threshold_s": INTERVENTION_TTC,
        "longitudinal_clearance_m": LONGITUDINAL_CLEARANCE,
        "lateral_clearance_m": LATERAL_CLEARANCE,
        "fallbacks": list(FALLBACKS),
    }


def predicted_ttc(
    obs: np.ndarray, throttle: float, position_scale: float, speed_scale: float, first_row: int, curvature: float = 0.0
) -> float:
    """The first time (s) within :data:`HORIZON` at which an observed vehicle is predicted in conflict (inf if none)."""
    ego_speed = float(obs[0, 3]) * speed_scale
    accel = throttle * (action_map.MAX_ACCEL if throttle >= 0 else action_map.MAX_BRAKE)
    rows = obs[first_row:]
    rows = rows[rows[:, 0] > 0.5]
    if not len(rows):
        return float("inf")
    px, py = rows[:, 1] * position_scale, rows[:, 2] * position_scale
    vx, vy = rows[:, 3] * speed_scale, rows[:, 4] * speed_scale  # relative to the ego, in its heading frame
    others_vx = vx + ego_speed  # the others' own velocity along the ego's heading
    s, speed = 0.0, ego_speed
    for step in range(1, int(round(HORIZON / DT)) + 1):
        new_speed = max(0.0, speed + accel * DT)
        s += 0.5 * (speed + new_speed) * DT
        speed = new_speed
        t = step * DT
        turn = curvature * s  # the ego's heading change along its arc
        if abs(curvature) > 1e-4:
            ex, ey = np.sin(turn) / curvature, (1.0 - np.cos(turn)) / curvature
        else:
            ex, ey = s, 0.0
        dx, dy = px + others_vx * t - ex, py + vy * t - ey
        c, si = np.cos(turn), np.sin(turn)
        lon, lat = dx * c + dy * si, -dx * si + dy * c  # in the ego's predicted heading frame
        if np.any((np.abs(lon) < LONGITUDINAL_CLEARANCE) & (np.abs(lat) < LATERAL_CLEARANCE) & (lon > -1.0)):
            return t
    return float("inf")


def _heading_of_motion(previous: np.ndarray, current: np.ndarray, position_scale: float) -> float | None:
    dx = (current[0, 1] - previous[0, 1]) * position_scale
    dy = (current[0, 2] - previous[0, 2]) * position_scale
    return float(np.arctan2(dy, dx)) if dx * dx + dy * dy > 0.25 else None


class SafetyLayer(gym.Wrapper):
    """The action inspector as a wrapper of the env: what the policy sends is inspected, and maybe replaced.

    Wrapping the env (not the policy) lets training and evaluation use the same layer:
    during training the agent learns with the layer in the loop (the transition stored is
    the agent's own action, the outcome that of the executed one, as in shielded RL).
    """

    def __init__(self, env: gym.Env):
        super().__init__(env)
        config = env.unwrapped.config
        if config.coordinates != "ego":
            raise ConfigError(f"the safety layer reads ego coordinates, got coordinates={config.coordinates!r}")
        if config.throttle_mode != "acceleration":
            raise ConfigError(f"the safety layer replaces accelerations, got throttle_mode={config.throttle_mode!r}")
        self.position_scale, self.speed_scale = config.position_scale, config.speed_scale
        self.first_row = first_neighbour_row(config)
        self._obs: np.ndarray | None = None
        self._heading: float | None = None  # of the ego's motion over the last step (world axes)
        self._curvature = 0.0
        self.interventions = 0

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        self._obs, self.interventions, self._heading, self._curvature = obs, 0, None, 0.0
        info["safety_interventions"] = 0
        return obs, info

    def inspect(self, action: np.ndarray) -> tuple[np.ndarray, bool]:
        """(the action to send, whether it was replaced)."""
        applied = action_map.validate(action)
        if self._obs is None or self._ttc(float(applied[0])) >= INTERVENTION_TTC:
            return applied.astype(np.float32), False
        for throttle in FALLBACKS:
            if throttle < applied[0] and self._ttc(throttle) >= INTERVENTION_TTC:
                return np.array([throttle, applied[1]], dtype=np.float32), True
        return np.array([min(float(applied[0]), FALLBACKS[-1]), applied[1]], dtype=np.float32), True

    def _ttc(self, throttle: float) -> float:
        return predicted_ttc(self._obs, throttle, self.position_scale, self.speed_scale, self.first_row, self._curvature)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        sent, replaced = self.inspect(action)
        self.interventions += replaced
        obs, reward, terminated, truncated, info = self.env.step(sent)
        heading = _heading_of_motion(self._obs, obs, self.position_scale)
        if heading is not None and self._heading is not None:
            travelled = float(np.hypot(*(obs[0, 1:3] - self._obs[0, 1:3]))) * self.position_scale
            self._curvature = float((heading - self._heading + np.pi) % (2 * np.pi) - np.pi) / travelled
        self._heading = heading
        self._obs = obs
        info["safety_interventions"] = self.interventions
        info["safety_replaced"] = replaced
        return obs, reward, terminated, truncated, info


class InterventionCost(gym.Wrapper):
    """Training reward minus ``cost`` for each action the safety layer replaced (outermost wrapper: after the
    objective's reward); evaluation never uses it."""

    def __init__(self, env: gym.Env, cost: float):
        super().__init__(env)
        self.cost = float(cost)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        if info.get("safety_replaced"):
            reward = float(reward) - self.cost
        return obs, reward, terminated, truncated, info
