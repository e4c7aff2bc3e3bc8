"""Table I features of the paper, scaled to [-1, 1].

The observation is a ``(1 + neighbours, 7)`` float32 array; each row is
``presence, x, y, vx, vy, lane_heading_difference, lane_distance`` (:data:`FEATURES`).
Row 0 is the ego, rows 1.. the nearest vehicles within the sensing radius, nearest
first; absent rows are all zeros (presence 0).

Scaling (every value then clipped to [-1, 1], so ``observation_space`` is exact):

============================  =====================================================
x, y                          metres / ``position_scale``
vx, vy                        m/s / ``speed_scale``
lane_heading_difference       radians / pi
lane_distance                 metres / lane width of the ego's lane
============================  =====================================================

``observation="extended"`` inserts one row after the ego row (:data:`CONTEXT_FEATURES`,
what Table I lacks to drive at the limit and to yield, none of it privileged: road signs,
the map, and the observed cars): presence 1, the lane's speed limit and the next lane's
(/ ``speed_scale``), the distance to the end of the lane (/ ``position_scale``), the TTC of
the nearest car in the ego's path computed from the observed rows
(:func:`sumo_env.frame.path_ttc`, / 10 s, 1 when none) and the share of the route driven.
The space is then ``(2 + neighbours, 7)``.

``observation="conflict"`` adds a second row to the extended one (:data:`CONFLICT_FEATURES`):
the ego's next give-way point, for learning to wait for a gap: presence 1, whether a
junction link where the ego must give way is near (1) or not (0), the distance to its
conflict point (/ ``position_scale``), the time the nearest priority vehicle needs to reach
that point (:attr:`~sumo_env.frame.Frame.yield_gap`, / 10 s), the ego's own time to it at
its speed (/ 10 s) and the margin between the two (/ 10 s, + = the priority vehicle comes
later); distance and times read 1 when nothing is near or coming. The priority vehicles
are cars in sensing range on the ring behind the ego's merge, and not turning off before
it (what their indicators show); the space is ``(3 + neighbours, 7)``.

``observation="following"`` adds a third row to the conflict one (:data:`FOLLOWING_FEATURES`), for
keeping a safe distance on a curved road: presence 1, the frame's TTC (/ 10 s, 1 when nothing
closes in) and its urgency ``min(1, 1 s / TTC)`` (0 when nothing closes in, 1 at a second or
less). The frame's TTC is the one the reward and the score read: the backend's leader along the
ego's lanes and its junction foes, looking 60 m ahead (the map and the cars on it), and the
straight-corridor path TTC of the extended row. That row alone is blind on a ring: the car ahead
along a 20 m radius curve is more than a lane's half width off the ego's tangent 10 m ahead, so
the corridor test misses it until the bodies nearly touch (docs/lab-notes.md, section 18). The
space is ``(4 + neighbours, 7)``.

``observation="following-gap"`` is the "following" one with two more columns in its third row
(:data:`FOLLOWING_GAP_FEATURES`): the bumper gap to the frame's leader (the backend's, along the ego's
lanes; / :data:`GAP_SCALE`, 1 when none within the look-ahead) and the closing speed to it (the ego's
speed minus the leader's, / ``speed_scale``, + = closing in; 0 without a leader). The TTC reads
"nothing closes in" while the ego stands, whatever the gap: a driver standing a metre behind a standing
car in a queue sees the same row as one with an empty road ahead (docs/lab-notes.md, section 28).

Coordinates (``coordinates`` option):

* **ego row**: x, y are the ego's position relative to the scenario's reference point
  (the roundabout centre) in world axes. vx, vy are world-frame velocities, except in
  ``"ego"`` coordinates, where they are the speed along and across the ego's lane
  (longitudinal, lateral; lateral + = left). lane_distance is measured to the nearest
  lane that continues the ego's route (see :attr:`EgoState.route_lane_offset`), so it
  also tells the agent which way to go for its exit.
* **neighbour rows**: ``"ego"``: position and velocity relative to the ego, rotated
  into the ego's heading (x forward, y left); ``"relative"``: relative, world axes;
  ``"absolute"``: like the ego row. lane_heading_difference and lane_distance are each
  vehicle's own, relative to its own lane.
"""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces

from sumo_env.config import EnvConfig
from sumo_env.frame import Frame, path_ttc

FEATURES = ("presence", "x", "y", "vx", "vy", "lane_heading_difference", "lane_distance")
CONTEXT_FEATURES = ("presence", "speed_limit", "next_speed_limit", "lane_end_distance", "path_ttc", "route_progress", "unused")
CONFLICT_FEATURES = ("presence", "give_way_ahead", "yield_distance", "yield_gap", "ego_time", "margin", "unused")
FOLLOWING_FEATURES = ("presence", "ttc", "ttc_urgency", "unused", "unused", "unused", "unused")
FOLLOWING_GAP_FEATURES = ("presence", "ttc", "ttc_urgency", "leader_gap", "leader_closing", "unused", "unused")
#: The "following-gap" row's leader gap is divided by this (m) and clipped: it resolves the queue's metres.
GAP_SCALE = 20.0
#: The context and conflict rows' times are divided by this (s) and clipped.
TTC_SCALE = 10.0
#: Rows between the ego row and the first neighbour row, per observation.
CONTEXT_ROWS = {"table1": 0, "extended": 1, "conflict": 2, "following": 3, "following-gap": 3}


def first_neighbour_row(config: EnvConfig) -> int:
    """Index of the first neighbour row of ``config``'s observation (after the ego row and any context rows)."""
    return 1 + CONTEXT_ROWS[config.observation]


def has_context_row(config: EnvConfig) -> bool:
    """Whether row 1 of the observation is the extended observation's context row (:data:`CONTEXT_FEATURES`)."""
    return CONTEXT_ROWS[config.observation] >= 1


def observation_space(config: EnvConfig) -> spaces.Box:
    """The exact space of :func:`observe` for ``config``."""
    rows = first_neighbour_row(config) + config.neighbours
    return spaces.Box(-1.0, 1.0, shape=(rows, len(FEATURES)), dtype=np.float32)


def _context_row(frame: Frame, config: EnvConfig) -> list[float]:
    ego = frame.ego
    ttc = path_ttc(ego, frame.neighbours)
    progress = frame.progress / frame.route_length if frame.route_length > 0 else 0.0
    return [
        1.0,
        _clip(ego.speed_limit / config.speed_scale),
        _clip(ego.next_speed_limit / config.speed_scale),
        _clip(ego.lane_end_distance / config.position_scale),
        _clip(ttc / TTC_SCALE),
        _clip(progress),
        0.0,
    ]


def _conflict_row(frame: Frame, config: EnvConfig) -> list[float]:
    distance = frame.yield_distance
    if distance == math.inf:
        return [1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0]
    gap = frame.yield_gap
    ego_time = distance / max(frame.ego.speed, 0.5)
    inv_ttc = 1.0 / TTC_SCALE
    margin = 1.0 if gap == math.inf else _clip((gap - ego_time) * inv_ttc)
    return [1.0, 1.0, _clip(distance / config.position_scale), _clip(gap * inv_ttc), _clip(ego_time * inv_ttc), margin, 0.0]


def _following_row(frame: Frame, config: EnvConfig) -> list[float]:
    ttc = frame.ttc
    if ttc == math.inf:
        row = [1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    else:
        row = [1.0, _clip(ttc / TTC_SCALE), 1.0 if ttc <= 1.0 else 1.0 / ttc, 0.0, 0.0, 0.0, 0.0]
    if config.observation == "following-gap":
        gap = frame.leader_gap
        if gap == math.inf:
            row[3] = 1.0
        else:
            row[3] = _clip(gap / GAP_SCALE)
            row[4] = _clip(frame.leader_closing / config.speed_scale)
    return row


def observe(frame: Frame, config: EnvConfig, reference: tuple[float, float]) -> np.ndarray:
    """Table I observation of ``frame`` (see module docstring)."""
    # Plain Python on at most a few dozen numbers: several times faster than numpy here.
    ego = frame.ego
    inv_pos, inv_speed, inv_width = 1.0 / config.position_scale, 1.0 / config.speed_scale, 1.0 / ego.lane_width
    inv_pi = 1.0 / math.pi
    coordinates = config.coordinates
    ego_vx, ego_vy = ego.vx, ego.vy
    if coordinates == "ego":
        first_vx, first_vy = ego.speed, ego.speed * math.tan(ego.lane_heading_difference)
    else:
        first_vx, first_vy = ego_vx, ego_vy
    rows = [
        [
            1.0,
            _clip((ego.x - reference[0]) * inv_pos),
            _clip((ego.y - reference[1]) * inv_pos),
            _clip(first_vx * inv_speed),
            _clip(first_vy * inv_speed),
            _clip(ego.lane_heading_difference * inv_pi),
            _clip(ego.route_lane_offset * inv_width),
        ]
    ]
    context = CONTEXT_ROWS[config.observation]
    if context:
        rows.append(_context_row(frame, config))
        if context >= 2:
            rows.append(_conflict_row(frame, config))
        if context >= 3:
            rows.append(_following_row(frame, config))
    if coordinates == "absolute":
        ox, oy, ovx, ovy = reference[0], reference[1], 0.0, 0.0
    else:
        ox, oy, ovx, ovy = ego.x, ego.y, ego_vx, ego_vy
    rotate = coordinates == "ego"
    c, s = math.cos(ego.heading), math.sin(ego.heading)
    for row in frame.neighbours[: config.neighbours]:
        x, y, vx, vy, heading_difference, lane_offset = row[:6]
        dx, dy, dvx, dvy = x - ox, y - oy, vx - ovx, vy - ovy
        if rotate:
            dx, dy = c * dx + s * dy, c * dy - s * dx
            dvx, dvy = c * dvx + s * dvy, c * dvy - s * dvx
        rows.append(
            [
                1.0,
                _clip(dx * inv_pos),
                _clip(dy * inv_pos),
                _clip(dvx * inv_speed),
                _clip(dvy * inv_speed),
                _clip(heading_difference * inv_pi),
                _clip(lane_offset * inv_width),
            ]
        )
    rows.extend(_ABSENT for _ in range(config.neighbours + 1 + context - len(rows)))
    return np.array(rows, dtype=np.float32)


_ABSENT = [0.0] * len(FEATURES)


def _clip(value: float) -> float:
    return -1.0 if value < -1.0 else (1.0 if value > 1.0 else value)
