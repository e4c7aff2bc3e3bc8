"""Backend-neutral snapshots of the driving scene.

A backend turns its simulator state into a :class:`Frame` once per env step; the
observation, reward and metrics are pure functions of frames, so they are the same
code on every backend and can be tested on hand-made frames.

Conventions (both backends): x/y in metres in the network's world frame, headings in
radians counter-clockwise from +x, lateral quantities positive to the *left* of the
direction of travel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

#: Columns of :attr:`Frame.neighbours`, one tuple per vehicle, nearest first.
NEIGHBOUR_COLUMNS = ("x", "y", "vx", "vy", "lane_heading_difference", "lane_offset", "distance", "heading")

Neighbour = tuple[float, float, float, float, float, float, float, float]


def nearest_first(row: Neighbour) -> tuple[float, float, float]:
    """Sort key of neighbour rows: distance, ties broken by position.

    Cars side by side at the same distance from the ego happen on multi-lane roads; the
    position makes their order independent of the order a simulator hands vehicles over."""
    return (row[6], row[0], row[1])


# Immutable records built on every step: NamedTuples, several times cheaper to create
# than frozen dataclasses on this hot path.
class EgoState(NamedTuple):
    """Kinematics of the automated vehicle, relative to its lane where it says so."""

    x: float
    """World x of the front-centre reference point (m)."""
    y: float
    """World y (m)."""
    speed: float
    """Speed along the heading (m/s, >= 0)."""
    heading: float
    """Heading (rad, counter-clockwise from +x)."""
    acceleration: float
    """Longitudinal acceleration over the last control period (m/s^2)."""
    lane_offset: float
    """Signed offset of the vehicle's centre from its current lane's centre line (m, + = left)."""
    lane_width: float
    """Width of the current lane (m)."""
    lane_heading_difference: float
    """Heading relative to the lane direction (rad, + = pointing left of the lane)."""
    route_lane_offset: float
    """Signed offset from the centre of the nearest lane that continues the ego's route (m).
    Equals ``lane_offset`` on a lane that continues the route."""
    speed_limit: float
    """Legal speed on the current lane (m/s)."""
    next_speed_limit: float = 0.0
    """Legal speed on the next lane of the route (m/s; the current one's on the route's last lane, 0 if unknown)."""
    lane_end_distance: float = math.inf
    """Metres to the end of the current lane (where the next one, e.g. a junction or the ring, begins)."""

    @property
    def vx(self) -> float:
        return self.speed * math.cos(self.heading)

    @property
    def vy(self) -> float:
        return self.speed * math.sin(self.heading)


class Frame(NamedTuple):
    """One observation of the scene, produced by a backend after each env step."""

    time: float
    """Simulated seconds since the episode started."""
    ego: EgoState
    neighbours: tuple[Neighbour, ...] = ()
    """Vehicles within the sensing radius, nearest first; fields :data:`NEIGHBOUR_COLUMNS` (world frame)."""
    ttc: float = math.inf
    """Time to collision with the most pressing conflict (leader or junction foe), inf if none (s)."""
    leader_gap: float = math.inf
    """Bumper-to-bumper gap (m) to the vehicle ahead along the ego's lanes (the backend's leader, the one in
    :attr:`ttc`), inf when none is within the TTC's look-ahead. Unlike the TTC it is finite while the ego stands."""
    leader_closing: float = 0.0
    """The ego's speed minus that leader's (m/s, + = closing in), 0 without a leader."""
    collided: bool = False
    """The ego collided during the last control period."""
    arrived: bool = False
    """The ego reached the end of its route (the target exit) during the last control period."""
    wrong_lane: bool = False
    """The ego is about to run out of a lane that does not continue its route (or has left the road)."""
    off_road: bool = False
    """The ego has left the drivable road (more than a lane width from its route's lanes)."""
    teleported: bool = False
    """The simulator removed the ego for being stuck (SUMO teleport): the episode is cut."""
    progress: float = 0.0
    """Distance driven along the route since the start of the episode (m)."""
    route_length: float = 0.0
    """Length of the ego's route (m)."""
    right_of_way_gap: float = math.inf
    """Set on the step the ego entered a conflict area where it must give way (a junction link that yields, e.g. a
    roundabout entry joining the ring): the seconds the nearest vehicle with priority over it, coming towards the
    conflict point and behind the ego, needed to reach that point at its speed (0 if it was in the area already);
    inf when the ego entered no such area during the step, or no priority vehicle was coming (:data:`YIELD_GAP`)."""
    collision_must_yield: bool | None = None
    """On a collision in a junction's conflict area: True when the ego had to give way to the vehicle it collided
    with, False when that vehicle had to give way to the ego; None for every other collision (and without one)."""
    yield_distance: float = math.inf
    """Metres from the ego to the conflict point of its next give-way link (the next junction link of its route
    where it must give way, once the ego is within :data:`YIELD_HORIZON` m of the link or in it: the point where
    its path joins the priority path); inf when no such link is that near."""
    yield_gap: float = math.inf
    """Seconds the nearest vehicle with priority over the ego at that link (coming towards the conflict point,
    behind the ego along it, and not turning off before it) needs to reach the conflict point at its speed; inf
    when no give-way link is near (``yield_distance`` inf) or no such vehicle is in sensing range. The
    continuous counterpart of :attr:`right_of_way_gap`, which is read once, on entering the link."""


#: Bumper-to-bumper correction of :func:`leader` gaps: both backends place vehicles so that the
#: distance between the ego's and the leader's reference points spans one car length (5 m).
CAR_LENGTH = 5.0


def leader(frame: Frame) -> tuple[float, float] | None:
    """(gap in m, speed along the ego's heading in m/s) of the vehicle ahead in the ego's lane, or None.

    "Ahead in the lane": the nearest neighbour with a positive distance along the ego's
    heading and a lateral distance under half the ego's lane width (a straight corridor;
    on a ring it looks along the tangent), not driving towards the ego (a car moving at
    more than 1 m/s against the ego's heading is oncoming traffic, e.g. on the other lane of
    an arm seen across a curve, not a leader). Backend-neutral, from the frame alone.
    """
    ego = frame.ego
    c, s = math.cos(ego.heading), math.sin(ego.heading)
    half = ego.lane_width / 2
    best: tuple[float, float] | None = None
    for row in frame.neighbours:
        dx, dy = row[0] - ego.x, row[1] - ego.y
        lon = dx * c + dy * s
        along = row[2] * c + row[3] * s
        if along < -1.0:
            continue
        if lon > 0 and abs(-dx * s + dy * c) < half and (best is None or lon < best[0]):
            best = (lon, along)
    if best is None:
        return None
    return max(0.0, best[0] - CAR_LENGTH), best[1]


#: Below this speed (m/s) the ego counts as standing: a vehicle that runs into it is at fault.
STANDING_SPEED = 0.5


def collision_at_fault(frame: Frame) -> bool | None:
    """On a collision frame: whether the ego caused it (None when the frame has no collision).

    **Right of way first**: a collision in a junction's conflict area between the ego and a
    vehicle one of them had to give way to (:attr:`Frame.collision_must_yield`, which the
    backend reads from the road's priorities) is the fault of the one that had to give way,
    whoever struck whom: an ego that enters the ring in front of a ring car and is hit in the
    side is at fault, and so is one that stands in the ring car's path.

    Otherwise the rule of nuPlan's closed-loop metrics, from the frame alone (both backends): the
    ego is *not* at fault when it was standing (under :data:`STANDING_SPEED`), or when the
    other vehicle, the nearest one, drove into it: the ego is ahead of it along the other's
    heading while the other is not ahead of the ego along the ego's heading (rear-ended,
    or hit in the side by a car that did not give way). Otherwise (the ego ran into a car
    ahead, or into the side of a car it should have let pass) it is at fault.
    """
    if not frame.collided:
        return None
    if frame.collision_must_yield is not None:
        return frame.collision_must_yield
    ego = frame.ego
    if ego.speed < STANDING_SPEED or not frame.neighbours:
        return ego.speed >= STANDING_SPEED
    other = frame.neighbours[0]
    dx, dy = ego.x - other[0], ego.y - other[1]
    ego_ahead_of_other = dx * math.cos(other[7]) + dy * math.sin(other[7]) > 0.0
    other_ahead_of_ego = -dx * math.cos(ego.heading) - dy * math.sin(ego.heading) > 0.0
    return not (ego_ahead_of_other and not other_ahead_of_ego)


#: Entering a conflict area where the ego must give way while a priority vehicle is less than this many seconds
#: from the conflict point is a right-of-way violation (:func:`right_of_way_violation`): a car coming round the
#: ring at 8.3 m/s is then under 17 m away. SUMO's own drivers accept gaps down to about 1 s (its jmTimegapMinor);
#: 2 s leaves that margin, so that a driver who merely takes a tight gap is not the one punished.
YIELD_GAP = 2.0
#: Metres before a give-way link within which a frame reports it (:attr:`Frame.yield_distance`, :attr:`Frame.yield_gap`).
YIELD_HORIZON = 40.0


def right_of_way_violation(frame: Frame, gap: float = YIELD_GAP) -> bool:
    """The ego entered a conflict area it must give way in while a priority vehicle was under ``gap`` seconds away."""
    return frame.right_of_way_gap < gap


#: A vehicle counts as in the ego's path when its centre line is this close (m) to the ego's: two 1.8 m
#: wide cars plus 0.2 m, so a car in the next lane of a 3.5 m wide road is not in it.
PATH_HALF_WIDTH = 2.0
#: ... and it heads the same way, within this angle of the ego's heading (rad): a car waiting at an entry
#: the ego drives past is not in its path, a leader that just took the exit while the ego stays on the ring is.
PATH_MAX_HEADING = math.radians(45.0)


def path_ttc(ego: EgoState, neighbours: tuple[Neighbour, ...], lookahead: float = 60.0) -> float:
    """Time to collision with the nearest vehicle physically in the ego's path (s; inf if none closes in).

    Backend-neutral, from the frame's own rows: a vehicle ahead of the ego (up to
    ``lookahead`` m), within :data:`PATH_HALF_WIDTH` of the ego's line of travel and
    heading within :data:`PATH_MAX_HEADING` of it, at bumper gap ``lon - CAR_LENGTH`` and
    closing speed ``ego speed - its speed along the ego's heading``; 0 once the bodies touch.
    It closes the simulators' blind spots: SUMO's leader query follows the ego's lanes, so a
    car that moves onto the other lane of a diverging junction (exit vs. ring) while still in
    front of the ego stops being its leader, and it is no junction foe either.
    """
    c, s = math.cos(ego.heading), math.sin(ego.heading)
    best = math.inf
    for row in neighbours:
        dx, dy = row[0] - ego.x, row[1] - ego.y
        lon = dx * c + dy * s
        if not 0.0 < lon <= lookahead or abs(-dx * s + dy * c) >= PATH_HALF_WIDTH:
            continue
        if abs((row[7] - ego.heading + math.pi) % (2 * math.pi) - math.pi) > PATH_MAX_HEADING:
            continue
        along = row[2] * c + row[3] * s
        gap = lon - CAR_LENGTH
        if gap <= 0.0:
            return 0.0
        closing = ego.speed - along
        if closing > 1e-6:
            best = min(best, gap / closing)
    return best


@dataclass(frozen=True)
class RoadGeometry:
    """The road network as drawn and plotted, in world metres (a backend's :meth:`road_geometry`)."""

    lanes: list[tuple[np.ndarray, float]]
    """(centre polyline (n, 2), width) per lane."""
    areas: list[np.ndarray] = field(default_factory=list)
    """Filled polygons (junction areas), each (n, 2)."""


@dataclass(frozen=True)
class VehicleBox:
    """One vehicle to draw: centre, heading (rad, CCW from +x), size."""

    x: float
    y: float
    heading: float
    length: float = 5.0
    width: float = 1.8
    ego: bool = False
