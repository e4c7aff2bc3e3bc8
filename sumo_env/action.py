"""The one place where an action becomes a physical command.

The action is ``Box(-1, 1, (2,))`` = ``[throttle, steering]`` (the paper's continuous
space):

* ``throttle`` in [-1, 0] brakes linearly up to :data:`MAX_BRAKE`; in [0, 1] it
  accelerates linearly up to :data:`MAX_ACCEL`. The env integrates speed itself and
  clamps it to ``[0, max_speed]``.
* ``steering`` is a *lateral-velocity command relative to the lane*, ``+1`` = the most
  to the right (the paper: -1 maximum left, +1 maximum right): the ego moves sideways at
  ``-steering * MAX_LATERAL_SPEED`` m/s (left positive). ``0`` keeps the current offset
  from the lane centre while the lane curves, so a policy steers relative to the road,
  the same on every backend. On SUMO this becomes a sublane move; on highway-env a small
  controller turns it into a steering angle.
* With ``steering_mode="offset"`` (both backends) ``steering`` is instead a *target offset from
  the centre of the ego's lane*, in lane widths (``+1`` = one lane width to the right, where the
  next lane's centre is; ``0`` = the centre): the ego moves towards it at
  ``(target - offset) / OFFSET_TIME`` m/s, within ``MAX_LATERAL_SPEED``
  (:func:`offset_command`). A policy's small bias then stays a small offset instead of being
  integrated into one, and exploration noise moves the car within its lane instead of off it.
* With ``throttle_mode="target"`` (both backends) ``throttle`` is instead a *target speed* as a share of the
  limit of the ego's lane: ``-1`` = standing, ``+1`` = the limit (the road sign's, none of it privileged; the
  ego's ``max_speed`` where the lane has none above it). The ego accelerates towards it at
  ``(target - speed) / max(control_period, T)`` (``T = env.target_speed_time``, 0.5 s by default) within
  ``[-MAX_BRAKE, MAX_ACCEL]``, as the scripted drivers
  track their desired speed (:func:`target_speed_command`): driving at the limit is a constant action, and
  exploration noise is a noisy target instead of a noisy acceleration integrated into the speed.
* With ``throttle_mode="target-ahead"`` the target is the same share of the speed the road allows *now, looking
  ahead*: the lane's limit, or less where the next lane's limit is lower, so that braking at
  :data:`AHEAD_DECEL` reaches it where the lane ends (:func:`limit_speed`, what the map-limit driver drives at;
  the road signs and the lane's length, none of it privileged). ``+1`` then slows smoothly ahead of a slower
  junction instead of braking hard on its first metre, as ``"target"``'s +1 must.
* With ``throttle_mode="acceleration-capped"`` ``throttle`` is the acceleration, as by default, capped at the one
  ``"target-ahead"``'s +1 asks for: the ego never drives past the speed the road allows looking ahead (a speed
  assistant; where that speed falls below the ego's, the cap brakes).

An action that is not finite is refused (:class:`~sumo_env.errors.ActionError`);
finite values outside [-1, 1] are clipped, as SB3 policies' Gaussian samples are.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sumo_env.errors import ActionError

#: Acceleration at throttle +1 (m/s^2).
MAX_ACCEL = 3.0
#: Deceleration at throttle -1 (m/s^2), positive number.
MAX_BRAKE = 6.0
#: Lateral speed at |steering| = 1 (m/s).
MAX_LATERAL_SPEED = 1.5
#: Deceleration (m/s^2) that ``throttle_mode="target-ahead"`` plans with to reach a lower limit where the lane ends
#: (the scripted limit drivers' comfortable braking).
AHEAD_DECEL = 2.0
#: Time constant (s) of the move towards a target offset (``steering_mode="offset"``): the scripted drivers'
#: centering time.
OFFSET_TIME = 1.0


@dataclass(frozen=True)
class Command:
    """A physical command for one control period, the backends' only input."""

    acceleration: float
    """Longitudinal acceleration (m/s^2), already clamped to [-MAX_BRAKE, MAX_ACCEL]."""
    lateral_speed: float
    """Lateral speed relative to the lane (m/s, + = left)."""
    steering: float = 0.0
    """The raw steering action in [-1, 1], for highway-env's native steering-angle mode only."""


def validate(action: object) -> np.ndarray:
    """Return ``action`` clipped to [-1, 1] as a float array of shape (2,), or raise :class:`ActionError`."""
    if isinstance(action, np.ndarray) and action.shape == (2,) and action.dtype.kind == "f":  # the common case, fast
        throttle, steering = float(action[0]), float(action[1])
        if not (math.isfinite(throttle) and math.isfinite(steering)):
            raise ActionError(f"action must be finite, got {[throttle, steering]} (NaN or infinity from the policy?)")
        return np.array((min(1.0, max(-1.0, throttle)), min(1.0, max(-1.0, steering))))
    if np.iscomplexobj(action):
        raise ActionError(f"action must be real numbers [throttle, steering], got {action!r}")
    try:
        array = np.asarray(action, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ActionError(f"action must be 2 numbers [throttle, steering], got {action!r}") from exc
    if array.shape != (2,):
        raise ActionError(f"action must have shape (2,) [throttle, steering], got shape {np.shape(action)}")
    if not np.all(np.isfinite(array)):
        raise ActionError(f"action must be finite, got {array.tolist()} (NaN or infinity from the policy?)")
    return np.clip(array, -1.0, 1.0)


def to_command(action: np.ndarray) -> Command:
    """Map a validated, clipped action to a :class:`Command`."""
    throttle, steering = float(action[0]), float(action[1])
    acceleration = throttle * (MAX_ACCEL if throttle >= 0 else MAX_BRAKE)
    return Command(acceleration=acceleration, lateral_speed=-steering * MAX_LATERAL_SPEED, steering=steering)


def offset_command(action: np.ndarray, lane_offset: float, lane_width: float) -> Command:
    """Map a validated action to a :class:`Command` in ``steering_mode="offset"``: steering is the target offset from
    the lane centre in lane widths (+ = right), ``lane_offset`` (m, + = left) where the ego is now."""
    command = to_command(action)
    target = -float(action[1]) * lane_width
    lateral = min(MAX_LATERAL_SPEED, max(-MAX_LATERAL_SPEED, (target - lane_offset) / OFFSET_TIME))
    return Command(acceleration=command.acceleration, lateral_speed=lateral, steering=command.steering)


def target_speed_command(
    command: Command,
    throttle: float,
    speed: float,
    speed_limit: float,
    max_speed: float,
    control_period: float,
    time_constant: float = 0.5,
) -> Command:
    """``command`` with its acceleration replaced, in ``throttle_mode="target"``: ``throttle`` (validated, in [-1, 1])
    is the target speed as a share of ``speed_limit`` (m/s; ``max_speed`` caps it and stands in for a missing one),
    tracked from ``speed`` with the time constant ``max(control_period, time_constant)`` s within the acceleration
    limits (``env.target_speed_time``)."""
    limit = speed_limit if math.isfinite(speed_limit) and speed_limit > 0 else max_speed
    target = 0.5 * (throttle + 1.0) * min(limit, max_speed)
    current = speed if math.isfinite(speed) else 0.0
    acceleration = min(MAX_ACCEL, max(-MAX_BRAKE, (target - current) / max(control_period, time_constant)))
    return Command(acceleration=acceleration, lateral_speed=command.lateral_speed, steering=command.steering)


def limit_speed(speed_limit: float, next_speed_limit: float, lane_end_distance: float, decel: float) -> float:
    """The speed to drive now: the lane's limit, or less, so that braking at ``decel`` m/s^2 reaches the next lane's
    (lower) limit where the lane ends (2 m before it)."""
    ahead = next_speed_limit or speed_limit
    reach = math.sqrt(ahead * ahead + 2.0 * decel * max(0.0, lane_end_distance - 2.0))
    return min(speed_limit, reach)


def throttle_for(acceleration: float) -> float:
    """Inverse of the throttle mapping: the throttle that asks for ``acceleration`` (clipped)."""
    scale = MAX_ACCEL if acceleration >= 0 else MAX_BRAKE
    return float(min(1.0, max(-1.0, acceleration / scale)))


def steering_for(lateral_speed: float) -> float:
    """Inverse of the steering mapping: the steering that asks for ``lateral_speed`` (left +)."""
    return float(min(1.0, max(-1.0, -lateral_speed / MAX_LATERAL_SPEED)))


def offset_steering_for(lateral_speed: float, lane_offset: float, lane_width: float) -> float:
    """Inverse of :func:`offset_command`'s steering: the target offset (in lane widths, + = right, clipped) that asks
    for ``lateral_speed`` (left +) from ``lane_offset`` (m, + = left): where that speed takes the ego in
    :data:`OFFSET_TIME`."""
    target = lane_offset + lateral_speed * OFFSET_TIME
    return float(min(1.0, max(-1.0, -target / lane_width)))


def integrate_speed(speed: float, acceleration: float, dt: float, max_speed: float) -> float:
    """Speed after ``dt`` seconds at ``acceleration``, clamped to [0, max_speed]."""
    return min(max_speed, max(0.0, speed + acceleration * dt)) if math.isfinite(speed) else 0.0
