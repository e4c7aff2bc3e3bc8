"""The ego's lateral controller on highway-env: a lateral-speed command -> a steering angle.

highway-env's ego is a kinematic bicycle (wheelbase = its length, slip angle
``beta = atan(tan(delta) / 2)`` at the centre). :func:`steering_angle` aims its course (the
direction of travel: heading plus slip) at ``lane heading + asin(lateral speed / speed)``:
it asks for the lane's curvature times the speed plus the heading error over
:data:`HEADING_TIME_CONSTANT` as yaw rate, and inverts the bicycle model for the wheel
angle. Everything here is in highway-env's screen coordinates (y down, angles clockwise):
the backend mirrors the command into them.
"""

from __future__ import annotations

import math

#: Steering-angle limit of highway-env's ContinuousAction (rad).
MAX_STEERING_ANGLE = math.pi / 4
#: Heading-error time constant of the lateral controller (s).
HEADING_TIME_CONSTANT = 0.3
#: Below this speed (m/s) the controller steers as if at it (the bicycle model's inverse blows up at 0).
MIN_CONTROL_SPEED = 0.5
#: The largest lateral-to-longitudinal speed ratio asked for (|asin| argument).
MAX_LATERAL_RATIO = 0.9


def wrap(angle: float) -> float:
    """``angle`` in [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


def course(heading: float, steering: float) -> float:
    """Direction of travel of highway-env's bicycle model: heading plus the slip angle of its steering."""
    return heading + math.atan(0.5 * math.tan(steering))


def steering_angle(
    lateral_speed: float, speed: float, heading: float, lane_heading: float, curvature: float, length: float
) -> float:
    """The wheel angle (rad, highway-env's sign) that turns the car's course to the lane heading plus
    ``asin(lateral_speed / speed)``.

    Args:
        lateral_speed: wanted speed across the lane (m/s, highway-env's sign: + = towards +y, the right).
        speed: the car's speed (m/s).
        heading: the car's heading (rad).
        lane_heading: the lane's heading where the car is (rad).
        curvature: the lane's curvature there (rad/m, d heading / ds).
        length: the car's length (m), highway-env's wheelbase.
    """
    speed = max(speed, MIN_CONTROL_SPEED)
    relative = math.asin(max(-MAX_LATERAL_RATIO, min(MAX_LATERAL_RATIO, lateral_speed / speed)))
    # The course is the heading plus the bicycle model's slip angle, which on the lane's curve is
    # asin(curvature * L / 2): aim the heading that much short of the wanted course.
    slip = math.asin(max(-1.0, min(1.0, curvature * length / 2)))
    error = wrap(lane_heading + relative - slip - heading)
    yaw_rate = speed * curvature + error / HEADING_TIME_CONSTANT  # follow the lane's curve, then the heading
    beta = math.asin(max(-1.0, min(1.0, yaw_rate * (length / 2) / speed)))
    delta = math.atan(2 * math.tan(beta))
    return max(-MAX_STEERING_ANGLE, min(MAX_STEERING_ANGLE, delta))


def lane_curvature(lane: object, s: float, ds: float = 0.5) -> float:
    """d heading / ds of a highway-env lane at ``s`` (central difference)."""
    heading_at = lane.heading_at  # type: ignore[attr-defined]
    return wrap(heading_at(s + ds) - heading_at(s - ds)) / (2 * ds)
