"""Human traffic on highway-env: IDM/MOBIL drivers entering with exponential headways.

Each entry spawns vehicles at the scenario's volume (veh/h per entry->exit pair, times the
env's ``demand_scale``) to a random exit; a vehicle leaves at the end of its exit edge,
when it leaves the road or when it crashes among humans. On straight roads the road can be
filled at random first (``initial_density``).

The drivers are :class:`HumanDriver`, highway-env's ``IDMVehicle`` with one change: the
vehicle it follows. highway-env's IDM looks for its leader on its own lane segment only
(``Road.neighbour_vehicles`` with ``neighbour_vehicles_connected_lanes`` off), so a car
just past a segment boundary, e.g. the ego waiting where an entry lane meets the ring, is
invisible to the driver behind it, who runs into it. Turning highway-env's connected-lane
search on does not fix it well: it looks into every next segment, also the ones off the
driver's route, and has drivers brake for cars on another branch. A ``HumanDriver`` looks
ahead along its own route (its lane, then the next lanes of its planned route, up to
:data:`LOOKAHEAD` metres) and follows the nearest vehicle whose body reaches into them, the
ego included. And it gives way where an entry joins a roundabout's ring, as SUMO's drivers
do at its junctions (highway-env's drivers merge blindly): on an entry lane it stops before
the ring unless every vehicle coming round the ring reaches the merge point more than
:data:`CRITICAL_GAP` seconds after it could clear it.
"""

from __future__ import annotations

import math
import weakref
from typing import Any

import numpy as np
from highway_env import utils
from highway_env.road.road import Road, RoadNetwork
from highway_env.vehicle.behavior import IDMVehicle
from highway_env.vehicle.kinematics import Vehicle

from sumo_env.backends.highway.road import RING_NODES, Edge, edge, lane_coordinates
from sumo_env.scenarios import HighwayConfig, check_distribution

#: Spawn only when no vehicle is this close to the spawn point (m).
SPAWN_CLEARANCE = 15.0
#: A driver's desired speed on a lane without a limit (m/s), times its speed factor.
DESIRED_SPEED = 20.0
#: Humans leave this close (m) to the end of their destination edge.
EXIT_MARGIN = 5.0
#: How far ahead along its route (m) a human driver looks for the vehicle to follow.
LOOKAHEAD = 50.0
#: A vehicle is in a lane when its body reaches within this margin (m) of the lane's edge: a car parallel to
#: the lane as highway-env's own test has it (centre within half the width + 1 m), and a car at an angle
#: as soon as its nose or tail crosses the edge (a car stopped where an entry meets the ring sticks into it).
BODY_MARGIN = 0.1


#: Gap acceptance at a roundabout entry (s): a ring vehicle that reaches the merge point sooner after
#: the driver than this makes it wait.
CRITICAL_GAP = 3.0
#: Ring vehicles up to this far (m) before the merge point are looked at.
YIELD_LOOKBACK = 40.0
#: A driver waiting at an entry stops with its centre this far (m) before the yield point.
STOP_MARGIN = 1.0


class _StopLine:
    """What a driver who must give way follows: a standing object at the yield point."""

    speed = 0.0
    velocity = np.zeros(2)
    LENGTH = 0.0


STOP_LINE = _StopLine()


class HumanDriver(IDMVehicle):
    """highway-env's IDM/MOBIL driver that follows the nearest vehicle ahead along its own route (module docstring)."""

    #: (network, lane index, next edge) -> lane id taken on the next edge; the geometry never changes.
    _next_ids: weakref.WeakKeyDictionary[RoadNetwork, dict[tuple, int]] = weakref.WeakKeyDictionary()

    def act(self, action: dict | str | None = None) -> None:
        """IDMVehicle.act with the leader found along the route (:meth:`leader_on_route`)."""
        if self.crashed:
            return
        command: dict[str, float] = {}
        limit = self.lane.speed_limit if self.lane is not None else None
        self.target_speed = getattr(self, "speed_factor", 1.0) * (limit if limit is not None else DESIRED_SPEED)
        self.follow_road()
        if self.enable_lane_change:
            self.change_lane_policy()
        command["steering"] = float(
            _clip(self.steering_control(self.target_lane_index), -self.MAX_STEERING_ANGLE, self.MAX_STEERING_ANGLE)
        )
        front, self._front_gap = self.leader_on_route(self.lane_index)
        self._front = front
        acceleration = self.acceleration(ego_vehicle=self, front_vehicle=front)
        if self.lane_index != self.target_lane_index:  # changing lane: mind the leaders of both lanes
            target_front, target_gap = self.leader_on_route(self.target_lane_index)
            self._front, self._front_gap = target_front, target_gap
            acceleration = min(acceleration, self.acceleration(ego_vehicle=self, front_vehicle=target_front))
        command["acceleration"] = float(_clip(acceleration, -self.ACC_MAX, self.ACC_MAX))
        Vehicle.act(self, command)  # as IDMVehicle.act: skip ControlledVehicle.act, which would override it

    def steering_control(self, target_lane_index: tuple) -> float:
        """highway-env's ``ControlledVehicle.steering_control``, the same arithmetic with scalar clips (np.clip on a
        float costs more than the rest of the controller); the same angle to the last bit."""
        target_lane = self.road.network.get_lane(target_lane_index)
        s, lateral = lane_coordinates(self.road, target_lane, self)
        future_heading = target_lane.heading_at(s + self.speed * self.TAU_PURSUIT)
        lateral_speed_command = -self.KP_LATERAL * lateral
        heading_command = np.arcsin(_clip(lateral_speed_command / utils.not_zero(self.speed), -1, 1))
        heading_ref = future_heading + _clip(heading_command, -np.pi / 4, np.pi / 4)
        heading_rate_command = self.KP_HEADING * utils.wrap_to_pi(heading_ref - self.heading)
        slip_angle = np.arcsin(_clip(self.LENGTH / 2 / utils.not_zero(self.speed) * heading_rate_command, -1, 1))
        steering_angle = np.arctan(2 * np.tan(slip_angle))
        return float(_clip(steering_angle, -self.MAX_STEERING_ANGLE, self.MAX_STEERING_ANGLE))

    def acceleration(self, ego_vehicle: Any, front_vehicle: Any = None, rear_vehicle: Any = None) -> float:
        """highway-env's IDM acceleration (``IDMVehicle.acceleration``), its speed clip done on the scalar."""
        if not ego_vehicle or not isinstance(ego_vehicle, Vehicle):
            return 0
        target_speed = getattr(ego_vehicle, "target_speed", 0)
        if ego_vehicle.lane and ego_vehicle.lane.speed_limit is not None:
            target_speed = _clip(target_speed, 0, ego_vehicle.lane.speed_limit)
        acceleration = self.COMFORT_ACC_MAX * (
            1 - np.power(max(ego_vehicle.speed, 0) / abs(utils.not_zero(target_speed)), self.DELTA)
        )
        if front_vehicle:
            d = ego_vehicle.lane_distance_to(front_vehicle)
            acceleration -= self.COMFORT_ACC_MAX * np.power(self.desired_gap(ego_vehicle, front_vehicle) / utils.not_zero(d), 2)
        return acceleration

    def lane_distance_to(self, vehicle: Any, lane: Any = None) -> float:
        """The gap IDM uses: along the route to the leader found by :meth:`leader_on_route`, else highway-env's."""
        if lane is None and vehicle is getattr(self, "_front", None) and vehicle is not None:
            return self._front_gap
        return super().lane_distance_to(vehicle, lane)

    def leader_on_route(self, lane_index: tuple) -> tuple[Any, float]:
        """(the nearest vehicle ahead on ``lane_index`` and the next lanes of the route, distance along them in m)."""
        road, network = self.road, self.road.network
        s = lane_coordinates(road, network.get_lane(lane_index), self)[0]
        lanes = self._lanes_ahead(network, lane_index, s)
        best, best_s = None, np.inf
        px, py = float(self.position[0]), float(self.position[1])
        hx, hy = math.cos(self.heading), math.sin(self.heading)
        for v in self.road.vehicles:
            if v is self:
                continue
            dx, dy = float(v.position[0]) - px, float(v.position[1]) - py
            if dx * dx + dy * dy > LOOKAHEAD * LOOKAHEAD or dx * hx + dy * hy < -self.LENGTH:
                continue  # too far, or behind: never a leader (cheap test before the lane projections)
            for lane, offset in lanes:
                s_v, lat_v = lane_coordinates(road, lane, v)
                if not in_lane(lane, v, s_v, lat_v):
                    continue
                s_v += offset
                if s <= s_v < best_s:
                    best, best_s = v, s_v
                break
        stop = self._yield_point(network, lane_index, s)
        if stop is not None and stop - s < best_s - s:
            return STOP_LINE, float(stop - s)
        return best, float(best_s - s)

    def _yield_point(self, network: RoadNetwork, lane_index: tuple, s: float) -> float | None:
        """On an entry lane whose merge with the ring is not free: where to stop (a gap in ``s`` coordinates)."""
        if not is_entry_lane(lane_index):
            return None
        line, ring_lanes = self._entry_geometry(network, lane_index)
        lane = network.get_lane(lane_index)
        if s > line:  # past the yield point: committed
            return None
        speed = max(float(self.speed), 1.0)
        clear_time = (lane.length - s) / speed + self.LENGTH / speed  # to reach the merge point and clear it
        for v in self.road.vehicles:
            if v is self:
                continue
            for ring, before in ring_lanes:
                s_v, lat_v = lane_coordinates(self.road, ring, v)
                to_go = before + ring.length - s_v  # along the ring to the merge point
                if not (-v.LENGTH <= to_go <= YIELD_LOOKBACK and -v.LENGTH <= s_v) or not in_lane(ring, v, s_v, lat_v):
                    continue
                arrival = to_go / max(float(v.speed), 0.1)
                if arrival < clear_time + CRITICAL_GAP:
                    return line + self.DISTANCE_WANTED - STOP_MARGIN
                break
        return None

    def _entry_geometry(self, network: RoadNetwork, lane_index: tuple) -> tuple[float, list[tuple[Any, float]]]:
        return entry_geometry(network, lane_index, self.LENGTH)

    def _lanes_ahead(self, network: RoadNetwork, lane_index: tuple, s: float) -> list[tuple[Any, float]]:
        """``[(lane, offset of its start in the first lane's coordinates)]``: the lane, then the route's next ones
        that start within :data:`LOOKAHEAD` of ``s`` (the driver's position on the first)."""
        lane = network.get_lane(lane_index)
        out = [(lane, 0.0)]
        route = [r[:2] for r in (self.route or [])]
        edges = route[route.index(lane_index[:2]) + 1 :] if lane_index[:2] in route else []
        offset, current = lane.length, lane_index
        for next_edge in edges:
            if offset - s > LOOKAHEAD:
                break
            current = (next_edge[0], next_edge[1], self._next_id(network, current, next_edge))
            nxt = network.get_lane(current)
            out.append((nxt, offset))
            offset += nxt.length
        return out

    def _next_id(self, network: RoadNetwork, lane_index: tuple, edge: tuple[str, str]) -> int:
        cache = self._next_ids.setdefault(network, {})
        key = (lane_index, edge)
        if key not in cache:
            here, ahead = network.graph[lane_index[0]][lane_index[1]], network.graph[edge[0]][edge[1]]
            if len(here) == len(ahead):
                cache[key] = lane_index[2]
            else:
                end = network.get_lane(lane_index).position(network.get_lane(lane_index).length, 0.0)
                cache[key] = min(range(len(ahead)), key=lambda i: float(np.linalg.norm(ahead[i].position(0.0, 0.0) - end)))
        return cache[key]


#: (network, entry lane index, car length) -> :func:`entry_geometry`; the geometry never changes.
_ENTRY_GEOMETRY: weakref.WeakKeyDictionary[RoadNetwork, dict[tuple, tuple[float, list[tuple[Any, float]]]]] = (
    weakref.WeakKeyDictionary()
)


def is_entry_lane(lane_index: tuple) -> bool:
    """A lane that joins a roundabout's ring from outside it (where a driver must give way)."""
    return lane_index[1] in RING_NODES and lane_index[0] not in RING_NODES


def entry_geometry(network: RoadNetwork, lane_index: tuple, length: float) -> tuple[float, list[tuple[Any, float]]]:
    """(the yield point of an entry lane: the last position on it whose car body (``length`` m) stays clear of the
    ring, the ring lanes of the two segments before the entry's merge node, each with its distance to it)."""
    cache = _ENTRY_GEOMETRY.setdefault(network, {})
    key = (lane_index, length)
    if key not in cache:
        lane = network.get_lane(lane_index)
        node = lane_index[1]
        last = [
            (start, ln)
            for start, tos in network.graph.items()
            if start in RING_NODES
            for end, lanes in tos.items()
            if end == node
            for ln in lanes
        ]
        ring_lanes = [(ln, 0.0) for _start, ln in last]
        for start, ln in last:
            ring_lanes += [
                (before, ln.length)
                for s0, tos in network.graph.items()
                if s0 in RING_NODES
                for end, lanes in tos.items()
                if end == start
                for before in lanes
            ]
        line = 0.0
        for s in np.arange(lane.length, 0.0, -0.5):
            point = lane.position(float(s), 0.0)
            clear = all(
                abs(ring.local_coordinates(point)[1]) > ring.width_at(0.0) / 2 + length / 2 + STOP_MARGIN
                for ring, _before in ring_lanes
            )
            if clear:
                line = float(s)
                break
        cache[key] = (line, ring_lanes)
    return cache[key]


class Traffic:
    """The human demand of one scenario on highway-env (module docstring)."""

    def __init__(self, task: HighwayConfig, vehicles_per_hour: float, speed_factor: str = "normc(1,0.1,0.8,1.2)"):
        self.task = task
        self.speed_factor = check_distribution(speed_factor, "traffic.speed_factor")
        self.rate = vehicles_per_hour / 3600.0
        self.entries: list[Edge] = [edge(e) for e in (task.human_entries or task.entries)]
        self.u_turns = {tuple(u.split("-")) for u in task.u_turns}
        self.crashed_humans = 0
        """Human drivers removed after crashing (into each other or the ego), since the counter was reset."""

    def exits_from(self, entry: Edge) -> list[str]:
        """Destinations a vehicle entering at ``entry`` may have (no U-turns)."""
        return [x for x in self.task.exits if (entry[0], x) not in self.u_turns]

    def spawn(self, road: Road, rng: np.random.Generator, dt: float) -> None:
        """One simulation step of arrivals at every entry."""
        if self.rate <= 0:
            return
        for entry in self.entries:
            exits = self.exits_from(entry)
            lanes = road.network.graph[entry[0]][entry[1]]
            if rng.random() >= self.rate * len(exits) * dt:
                continue
            lane_id = int(rng.integers(len(lanes)))
            lane = lanes[lane_id]
            spot = lane.position(0.0, 0.0)
            if any(np.linalg.norm(v.position - spot) < SPAWN_CLEARANCE for v in road.vehicles):
                continue
            add_human(road, rng, (entry[0], entry[1], lane_id), 0.0, exits[int(rng.integers(len(exits)))], self.speed_factor)

    def place_initial(self, road: Road, rng: np.random.Generator, count: int) -> None:
        """Straight roads: ``count`` vehicles spread along the first edge around the ego's start."""
        entry = edge(self.task.entries[0])
        lanes = road.network.graph[entry[0]][entry[1]]
        for _ in range(count):
            lane_id = int(rng.integers(len(lanes)))
            s = float(rng.uniform(0.0, self.task.ego_start + (self.task.goal_distance or 0.0)))
            spot = lanes[lane_id].position(s, 0.0)
            if any(np.linalg.norm(v.position - spot) < SPAWN_CLEARANCE for v in road.vehicles):
                continue
            add_human(road, rng, (entry[0], entry[1], lane_id), s, self.task.exits[0], self.speed_factor)

    def retire(self, road: Road, keep: Any, remove_crashed: bool = True) -> None:
        """Remove humans that reached their exit, left the road, or crashed (never ``keep``; crashed ones stay with
        ``remove_crashed=False``, so the ego's last frame still shows the car it collided with)."""
        kept = []
        for v in road.vehicles:
            if v is keep:
                kept.append(v)
                continue
            lane = v.lane
            s = lane.local_coordinates(v.position)[0] if lane is not None else 0.0
            done = v.lane_index[1] == getattr(v, "destination_node", None) and s > lane.length - EXIT_MARGIN
            if not (done or (v.crashed and remove_crashed)):
                kept.append(v)
            elif v.crashed:
                self.crashed_humans += 1
        road.vehicles[:] = kept

    @staticmethod
    def no_reversing(road: Road) -> None:
        """highway-env's IDM can brake a car to negative speeds (its MIN_SPEED is -40 m/s): stop it at 0."""
        for v in road.vehicles:
            if v.speed < 0.0:
                v.speed = 0.0


def _clip(x: float, low: float, high: float) -> float:
    """``np.clip`` of one number (the same value; NaN stays NaN)."""
    return low if x < low else high if x > high else x


def in_lane(lane: Any, vehicle: Any, s: float, lateral: float) -> bool:
    """Whether ``vehicle`` (at lane coordinates ``s``, ``lateral``) reaches into ``lane`` with its body."""
    length = vehicle.LENGTH
    if not -length <= s < lane.length + length:
        return False
    angle = float(lane.local_angle(vehicle.heading, s))
    reach = abs(length / 2 * np.sin(angle)) + abs(vehicle.WIDTH / 2 * np.cos(angle))  # half its extent across the lane
    return abs(lateral) - reach < lane.width_at(s) / 2 + BODY_MARGIN


def add_human(
    road: Road,
    rng: np.random.Generator,
    lane_index: tuple,
    s: float,
    destination: str,
    speed_factor: tuple[float, float, float, float] = (1.0, 0.1, 0.8, 1.2),
) -> None:
    """One :class:`HumanDriver` at ``s`` on ``lane_index``, bound for ``destination``, behaviour randomised."""
    lane = road.network.get_lane(lane_index)
    mean, dev, low, high = speed_factor
    vehicle = HumanDriver.make_on_lane(road, lane_index, longitudinal=s, speed=0.8 * lane.speed_limit)
    vehicle.speed_factor = float(np.clip(rng.normal(mean, dev), low, high))
    vehicle.target_speed = vehicle.speed_factor * lane.speed_limit
    vehicle.plan_route_to(destination)
    vehicle.randomize_behavior()
    vehicle.destination_node = destination
    road.vehicles.append(vehicle)
