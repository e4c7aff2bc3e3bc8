"""The paper's integrated reward (equations 1-12), as pure functions.

Every function takes plain numbers, so each term can be checked by hand; :func:`rewards`
applies them to a :class:`~sumo_env.frame.Frame` and returns every term, which the env
puts in ``info["rewards"]``.

Choices where the paper is open (each tested in ``tests/test_reward.py``):

* **R_LC (eq. 1)** is clipped to [-1, 1]: an offset of one lane width gives -3 before
  the clip, which would dominate R_safe after leaving the lane.
* **R_TTC (eq. 2)** is 1 when there is no conflict (TTC = inf), and clipped below at
  ``RewardConfig.ttc_floor`` (default -5, reached at TTC = 0.5 s) instead of tending to
  minus infinity; a collision (TTC = 0) gets the floor.
* **R_efficient (eq. 4-5)** is clipped to [0, 1]; eq. 5 is 0 at v_max.
* **R_comfort (eq. 6-8)**: the rates are the absolute change of each action component
  per control step (each at most 2), so R_comfort stays in [0, 1]. On the first step of
  an episode the previous action is taken equal to the current one (rate 0).
* **VSP (eq. 9)** is in kW/t with v in m/s and a in m/s^2; **R_energy (eq. 10)** clips
  VSP to [0, VSP_max] (braking, VSP < 0, costs no energy and scores 1), with VSP_max
  the VSP at v_max under full acceleration.
"""

from __future__ import annotations

import math

from sumo_env.action import MAX_ACCEL
from sumo_env.config import RewardConfig
from sumo_env.frame import Frame, right_of_way_violation

#: Keys of ``info["rewards"]``, in this order.
TERMS = (
    "lane_centering",
    "ttc",
    "safe",
    "efficient",
    "comfort",
    "energy",
    "arrive",
    "collision",
    "right_of_way",
    "off_road",
    "timeout",
    "progress",
    "total",
)


def lane_centering_reward(lane_offset: float, lane_width: float) -> float:
    """Eq. 1: ``1 - (offset / (width / 2))^2``, clipped to [-1, 1]."""
    value = 1.0 - (lane_offset / (lane_width / 2.0)) ** 2
    return max(-1.0, value)


def ttc_reward(ttc: float, threshold: float = 3.0, floor: float = -5.0) -> float:
    """Eq. 2: ``1 - threshold / TTC``; 1 with no conflict (inf), clipped below at ``floor``."""
    if math.isinf(ttc):
        return 1.0
    if ttc <= 0.0:
        return floor
    return max(floor, 1.0 - threshold / ttc)


def safety_reward(r_ttc: float, r_lc: float, ttc_weight: float = 0.7, lane_centering_weight: float = 0.3) -> float:
    """Eq. 3: ``0.7 R_TTC + 0.3 R_LC``."""
    return ttc_weight * r_ttc + lane_centering_weight * r_lc


def efficiency_reward(speed: float, speed_limit: float, max_speed: float) -> float:
    """Eq. 4 below the limit (``v / v_limit``), eq. 5 above it; clipped to [0, 1]."""
    if speed <= speed_limit:
        return max(0.0, speed / speed_limit)
    if max_speed <= speed_limit:
        return 0.0
    return min(1.0, max(0.0, 1.0 - (speed - speed_limit) / (max_speed - speed_limit)))


def comfort_reward(throttle_rate: float, steering_rate: float) -> float:
    """Eq. 8: ``1 - (|d throttle| + |d steering|) / 4`` with the rates per control step (eq. 6-7)."""
    return 1.0 - (abs(float(throttle_rate)) + abs(float(steering_rate))) / 4.0


def vehicle_specific_power(speed: float, acceleration: float) -> float:
    """Eq. 9 (Jimenez, no slope): ``v (1.1 a + 0.132) + 0.000302 v^3`` in kW/t."""
    return speed * (1.1 * acceleration + 0.132) + 0.000302 * speed**3


def max_vehicle_specific_power(max_speed: float, max_accel: float = MAX_ACCEL) -> float:
    """VSP_max of eq. 10: VSP at top speed under full acceleration."""
    return vehicle_specific_power(max_speed, max_accel)


def energy_reward(vsp: float, vsp_max: float) -> float:
    """Eq. 10: ``1 - VSP / VSP_max`` with VSP clipped to [0, VSP_max]."""
    return 1.0 - min(vsp_max, max(0.0, vsp)) / vsp_max


def arrive_reward(arrived: bool) -> float:
    """Eq. 11: 1 on the step the ego reaches its target exit, else 0."""
    return 1.0 if arrived else 0.0


def progress_shaping(previous: float, current: float, gamma: float) -> float:
    """Potential-based shaping ``gamma * phi(s') - phi(s)`` with phi = the share of the route driven."""
    return gamma * current - previous


def rewards(
    frame: Frame,
    action_change: tuple[float, float],
    vsp: float,
    config: RewardConfig,
    max_speed: float,
    previous_progress: float = 0.0,
    done: bool = False,
    timed_out: bool = False,
) -> dict[str, float]:
    """All reward terms for one step; ``total`` is eq. 12 (plus the optional collision, right-of-way, off-road,
    time-out, offset and progress terms).

    ``action_change`` is the absolute change of (throttle, steering) since the last step and
    ``vsp`` the ego's :func:`vehicle_specific_power`, which the env also reports in ``info``;
    ``previous_progress`` the share of the route driven before the step, ``done`` whether the
    step ends the episode (the progress potential of a final state is 0), ``timed_out`` whether it cuts the episode short
    of the exit (out of time, or the stuck ego removed by the simulator).
    """
    ego = frame.ego
    r_lc = lane_centering_reward(ego.lane_offset, ego.lane_width)
    r_ttc = ttc_reward(0.0 if frame.collided else frame.ttc, config.ttc_threshold, config.ttc_floor)
    r_safe = safety_reward(r_ttc, r_lc, config.ttc_weight, config.lane_centering_weight)
    r_eff = efficiency_reward(ego.speed, ego.speed_limit, max_speed)
    r_comfort = comfort_reward(*action_change)
    r_energy = energy_reward(vsp, max_vehicle_specific_power(max_speed))
    r_arrive = arrive_reward(frame.arrived and not frame.collided)
    r_collision = 1.0 if frame.collided else 0.0
    r_right_of_way = 1.0 if right_of_way_violation(frame) else 0.0
    r_off_road = 1.0 if frame.off_road else 0.0
    r_timeout = 1.0 if timed_out else 0.0
    share = frame.progress / frame.route_length if frame.route_length > 0 else 0.0
    r_progress = progress_shaping(previous_progress, 0.0 if done else share, config.gamma)
    total = (
        config.safe * r_safe
        + config.efficient * r_eff
        + config.comfort * r_comfort
        + config.energy * r_energy
        + config.arrive * r_arrive
        + config.collision * r_collision
        + config.right_of_way * r_right_of_way
        + config.off_road * r_off_road
        + config.timeout * r_timeout
        + config.progress * r_progress
        + config.offset
    )
    return {
        "lane_centering": r_lc,
        "ttc": r_ttc,
        "safe": r_safe,
        "efficient": r_eff,
        "comfort": r_comfort,
        "energy": r_energy,
        "arrive": r_arrive,
        "collision": r_collision,
        "right_of_way": r_right_of_way,
        "off_road": r_off_road,
        "timeout": r_timeout,
        "progress": r_progress,
        "total": total,
    }
