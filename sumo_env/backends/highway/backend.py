"""HighwayBackend: the driving task on highway-env, in the same frames as the SUMO backend."""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
from highway_env.road.road import Road
from highway_env.vehicle.kinematics import Vehicle

from sumo_env.action import Command, integrate_speed
from sumo_env.backends.base import WRONG_LANE_HORIZON
from sumo_env.backends.highway import control
from sumo_env.backends.highway.render import Viewer, road_geometry
from sumo_env.backends.highway.road import RING_NODES, Edge, build_road, edge, edge_name, lanes_of
from sumo_env.backends.highway.route import RoutePosition, RouteTracker, route_edges
from sumo_env.backends.highway.traffic import SPAWN_CLEARANCE, Traffic, entry_geometry, in_lane, is_entry_lane
from sumo_env.backends.pool import MAX_SIMULATOR_SEED, StatePool
from sumo_env.config import EnvConfig
from sumo_env.errors import ScenarioError, UsageError
from sumo_env.frame import YIELD_HORIZON, EgoState, Frame, Neighbour, RoadGeometry, nearest_first, path_ttc
from sumo_env.scenarios import Scenario

#: Metres ahead within which the route lane's leader is reported (:attr:`Frame.leader_gap`; the SUMO backend's TTC look-ahead).
LEADER_LOOKAHEAD = 60.0
#: Miss distance under which two vehicles' closest approach counts as a conflict (m).
CONFLICT_DISTANCE = 2.5


class HighwayBackend:
    """A :class:`~sumo_env.backends.base.Backend` on highway-env (see :mod:`sumo_env.backends.highway`)."""

    reference_point = (0.0, 0.0)

    def __init__(self, config: EnvConfig, scenario: Scenario):
        if scenario.highway is None:
            raise ScenarioError(
                f"scenario {scenario.name!r} is not available on backend 'highway': its scenario.toml has no [highway] "
                "table (shipped scenarios with one: "
                f"{', '.join(_highway_scenarios())})"
            )
        self.config = config
        self.scenario = scenario
        self.task = scenario.highway
        self.dt = config.step_length
        self.traffic = Traffic(self.task, scenario.traffic.vehicles_per_hour * config.demand_scale, scenario.traffic.speed_factor)
        warmup = self.task.warmup if self.task.warmup is not None else scenario.episode.warmup
        self.pool = StatePool(self, warmup)
        self._rng = np.random.default_rng(0)
        self._lanes: list[Any] = []
        self._states: list[Road | None] = [None] * self.pool.size
        self._working: Road | None = None
        self.crashed_humans = 0
        ego_entries = self.task.ego_entries or self.task.entries
        self._routes = [(edge(e), x) for e in ego_entries for x in self.traffic.exits_from(edge(e))]
        self._road: Road | None = None
        self._ego: Vehicle | None = None
        self._route: RouteTracker | None = None
        self._position: RoutePosition | None = None
        self._route_length = 0.0
        self._inside = False
        """The ego was in a conflict area it must give way in after the last simulation step."""
        self._time = 0.0
        self._episode: dict[str, Any] = {}
        self._last: Frame | None = None
        self._viewer: Viewer | None = None

    # -------------------------------------------------------------- state pool (PoolHost)
    def restart(self, seed: int) -> None:
        self._rng = np.random.default_rng(seed)
        road = build_road(self.task, np.random.default_rng(seed))
        self._lanes = lanes_of(road)
        self.traffic.place_initial(road, self._rng, round(self.task.initial_density * self.config.demand_scale))
        self._working = road
        self.crashed_humans = 0
        """Human drivers that crashed in :meth:`simulate` (traffic without the ego) since the last restart."""

    def simulate(self, seconds: float) -> None:
        """Human traffic only (the pool's warm-up and refresh); crashes among humans are counted."""
        road = self._working
        before = self.traffic.crashed_humans
        for _ in range(round(seconds / self.dt)):
            self.traffic.spawn(road, self._rng, self.dt)
            road.act()
            road.step(self.dt)
            self.traffic.no_reversing(road)
            self.traffic.retire(road, keep=None)
        self.crashed_humans += self.traffic.crashed_humans - before

    def save(self, slot: int) -> None:
        self._states[slot] = self._copy(self._working)

    def load(self, slot: int) -> None:
        self._working = self._copy(self._states[slot])

    def _copy(self, road: Road) -> Road:
        """A deep copy of the vehicles; the road network and its lanes are shared (they never change)."""
        memo: dict[int, Any] = {id(road.network): road.network}
        memo.update({id(lane): lane for lane in self._lanes})
        return copy.deepcopy(road, memo)

    # ---------------------------------------------------------------- episode
    def reset(self, seed: int | None, rng: np.random.Generator, route: tuple[str, str] | None = None) -> Frame:
        self.pool.begin_episode(seed, rng)
        road = self._working
        road.np_random = np.random.default_rng(int(rng.integers(MAX_SIMULATOR_SEED)))
        self._rng = np.random.default_rng(int(rng.integers(MAX_SIMULATOR_SEED)))
        if route is None:
            entry, exit_node = self._routes[int(rng.integers(len(self._routes)))]
        else:
            entry, exit_node = self._entry(route[0]), route[1]
        edges = route_edges(road, entry, exit_node, self.scenario.name)
        tracker = RouteTracker(road, edges, self.task.ego_start)
        lanes = road.network.graph[entry[0]][entry[1]]
        lane = lanes[int(rng.integers(len(lanes))) if len(edges) == 1 else tracker.lane_ids[0][0]]
        start = self.task.ego_start
        spot = lane.position(start, 0.0)
        road.vehicles[:] = [v for v in road.vehicles if np.linalg.norm(v.position - spot) > SPAWN_CLEARANCE]
        ego = Vehicle(road, spot, heading=lane.heading_at(start), speed=self.scenario.ego.depart_speed)
        road.vehicles.append(ego)
        self._road, self._ego, self._route = road, ego, tracker
        goal = self.task.goal_distance
        self._route_length = float(goal if goal is not None else tracker.offsets[-1] - start)
        self._time = 0.0
        self._episode = {
            "entry": edge_name(entry),
            "exit": exit_node,
            "route": tuple(edge_name(e) for e in edges),
            "simulator_seed": self.pool.seed,
        }
        self._position = tracker.update(ego.position)
        self._inside = self._in_conflict_area()
        self._last = self._frame(collided=False, arrived=False, acceleration=0.0)
        return self._last

    def _entry(self, name: str) -> Edge:
        """An entry as ``info["entry"]`` reports it (``"ser-ses"``) or by its start node (``"ser"``)."""
        for text in self.task.entries:
            e = edge(text)
            if name in (e[0], text):
                return e
        raise ScenarioError(f"scenario {self.scenario.name} (highway): unknown entry {name!r}")

    def step(self, command: Command) -> Frame:
        if self._last is None:
            raise UsageError("step() after the episode ended: call reset()")
        road, ego, tracker = self._road, self._ego, self._route
        speed0 = float(ego.speed)
        collided = reached = False
        gap = math.inf
        for _ in range(self.config.substeps):
            target_speed = integrate_speed(float(ego.speed), command.acceleration, self.dt, self.config.max_speed)
            ego.action = {
                "acceleration": (target_speed - float(ego.speed)) / self.dt,
                "steering": self._steering(command),
            }
            self.traffic.spawn(road, self._rng, self.dt)
            road.act()  # the ego keeps the action set above: Vehicle.act(None) changes nothing
            road.step(self.dt)
            self._time += self.dt
            collided = bool(ego.crashed)
            self.traffic.no_reversing(road)
            self.traffic.retire(road, keep=ego, remove_crashed=not collided)
            self._position = tracker.update(ego.position)
            reached = self._position.progress >= self._route_length
            if collided or reached:
                break
            inside = self._in_conflict_area()
            if inside and not self._inside:  # the ego enters a conflict area it must give way in
                gap = min(gap, self._priority_gap())
            self._inside = inside
        arrived = reached and not collided
        frame = self._frame(collided, arrived, acceleration=(float(ego.speed) - speed0) / self.config.control_period, gap=gap)
        self._last = None if (collided or arrived or frame.wrong_lane) else frame
        return frame

    def _steering(self, command: Command) -> float:
        if self.config.steering_mode == "angle":
            return float(command.steering) * control.MAX_STEERING_ANGLE  # +1 = right, as in highway-env's screen frame
        ego, position = self._ego, self._position
        target, s_t = position.target, position.target_s
        # our lateral speed is left-positive in the mirrored frame: to the right (+) in highway-env's
        return control.steering_angle(
            -command.lateral_speed,
            float(ego.speed),
            float(ego.heading),
            target.heading_at(s_t),
            control.lane_curvature(target, s_t),
            ego.LENGTH,
        )

    # ------------------------------------------------------------ right of way
    def _in_conflict_area(self) -> bool:
        """The ego is on a roundabout entry lane past its yield point (its body reaches the ring's lanes)."""
        ego = self._ego
        index = ego.lane_index
        if index is None or not is_entry_lane(index):
            return False
        line, _ring = entry_geometry(self._road.network, index, ego.LENGTH)
        return float(ego.lane.local_coordinates(ego.position)[0]) > line

    def _priority_vehicles(self, index: tuple) -> list[tuple[Any, float]]:
        """(vehicle, metres it has to go along the ring to the merge point) of every vehicle on the ring lanes before
        entry lane ``index``'s merge node that drives through that node (not one that leaves the ring before it)."""
        network = self._road.network
        node = index[1]
        _line, ring_lanes = entry_geometry(network, index, self._ego.LENGTH)
        out = []
        for v in self._road.vehicles:
            if v is self._ego:
                continue
            for ring, before in ring_lanes:
                s_v, lat_v = ring.local_coordinates(v.position)
                if not in_lane(ring, v, s_v, lat_v):
                    continue
                route = [r[:2] for r in (getattr(v, "route", None) or [])]
                through = before == 0.0 or any(e[1] == node and e[0] in RING_NODES for e in route)
                if through:
                    out.append((v, before + ring.length - float(s_v)))
                break
        return out

    def _priority_gap(self, index: tuple | None = None, to_go: float | None = None) -> float:
        """Seconds the nearest priority vehicle behind the ego needs to reach the merge point of entry lane ``index``
        (the ego's own lane by default), the ego ``to_go`` metres from it (measured on its lane by default)."""
        ego = self._ego
        if index is None:
            index, lane = ego.lane_index, ego.lane
            to_go = float(lane.length) - float(lane.local_coordinates(ego.position)[0])
        gap = math.inf
        for v, distance in self._priority_vehicles(index):
            if distance > to_go:  # behind the ego along the merge (one ahead of it the ego follows)
                gap = min(gap, distance / max(float(v.speed), 0.1))
        return gap

    def _give_way_ahead(self) -> tuple[float, float]:
        """(:attr:`~sumo_env.frame.Frame.yield_distance`, :attr:`~sumo_env.frame.Frame.yield_gap`): the ego on a
        roundabout entry lane, or within :data:`~sumo_env.frame.YIELD_HORIZON` m of the one its route takes next."""
        ego, position = self._ego, self._position
        index = ego.lane_index
        if index is not None and is_entry_lane(index):
            to_go = float(ego.lane.length) - float(ego.lane.local_coordinates(ego.position)[0])
            return max(0.0, to_go), self._priority_gap(index, to_go)
        to_end = float(position.lane.length) - position.s
        if to_end > YIELD_HORIZON:
            return math.inf, math.inf
        route = self._route
        i = route.edge_index + 1
        if i >= len(route.edges) or not is_entry_lane(route.edges[i]):
            return math.inf, math.inf
        entry = (*route.edges[i], route.lane_ids[i][0])
        to_go = max(0.0, to_end) + float(self._road.network.get_lane(entry).length)
        return to_go, self._priority_gap(entry, to_go)

    def _collision_must_yield(self) -> bool | None:
        """Whether the ego had to give way to the car it collided with (True), that car to the ego (False), or neither."""
        ego, road = self._ego, self._road
        crashed = [v for v in road.vehicles if v is not ego and v.crashed]
        if not crashed:
            return None
        other = min(crashed, key=lambda v: float(np.linalg.norm(v.position - ego.position)))
        if self._in_conflict_area() and any(v is other for v, _d in self._priority_vehicles(ego.lane_index)):
            return True
        index = other.lane_index
        if index is not None and is_entry_lane(index):
            line, ring_lanes = entry_geometry(road.network, index, other.LENGTH)
            if float(other.lane.local_coordinates(other.position)[0]) > line:
                if any(road.network.get_lane(ego.lane_index) is ring for ring, _before in ring_lanes):
                    return False
        return None

    def _frame(self, collided: bool, arrived: bool, acceleration: float, gap: float = math.inf) -> Frame:
        ego, position = self._ego, self._position
        lane, s, lat = position.lane, position.s, position.lateral
        speed = float(ego.speed)
        heading_difference = -float(lane.local_angle(control.course(float(ego.heading), float(ego.action["steering"])), s))
        lane_width = float(lane.width_at(s))
        x, y = float(ego.position[0]), -float(ego.position[1])
        ego_state = EgoState(
            x=x,
            y=y,
            speed=speed,
            heading=-float(ego.heading),
            acceleration=acceleration,
            lane_offset=-lat,
            lane_width=lane_width,
            lane_heading_difference=heading_difference,
            route_lane_offset=-position.target_lateral,
            speed_limit=float(lane.speed_limit),
            next_speed_limit=position.next_speed_limit,
            lane_end_distance=max(0.0, float(lane.length) - s),
        )
        off_road = abs(lat) > lane_width  # more than a lane width from the nearest lane of the route
        ends_soon = lane.length - s < max(2.0, speed * WRONG_LANE_HORIZON)
        wrong_lane = (not position.continues and ends_soon) or off_road
        neighbours, ttc, leader_gap, leader_closing = neighbours_and_ttc(self._road, ego, position, self.config.sensing_radius)
        ttc = min(ttc, path_ttc(ego_state, neighbours))
        yield_distance, yield_gap = (math.inf, math.inf) if arrived else self._give_way_ahead()
        return Frame(
            time=self._time,
            ego=ego_state,
            neighbours=neighbours,
            ttc=0.0 if collided else ttc,
            leader_gap=leader_gap,
            leader_closing=leader_closing,
            collided=collided,
            arrived=arrived,
            wrong_lane=bool(wrong_lane and not arrived),
            off_road=bool(off_road),
            progress=min(position.progress, self._route_length),
            route_length=self._route_length,
            right_of_way_gap=gap,
            collision_must_yield=self._collision_must_yield() if collided else None,
            yield_distance=yield_distance,
            yield_gap=yield_gap,
        )

    def episode_info(self) -> dict[str, Any]:
        return dict(self._episode)

    def vehicle_count(self) -> int:
        """Vehicles on the road now (the ego included)."""
        return 0 if self._road is None else len(self._road.vehicles)

    # ---------------------------------------------------------------- rendering
    def road_geometry(self) -> RoadGeometry:
        return road_geometry(self._road if self._road is not None else self._working)

    def render(self, size: int, view_radius: float) -> np.ndarray:
        """highway-env's own image of the road around the ego (offscreen; its y axis down, as highway-env shows it)."""
        return self._draw(size, view_radius, window=False)

    def show(self, size: int, view_radius: float) -> None:
        """Human mode: redraw highway-env's pygame window (needs a display)."""
        self._draw(size, view_radius, window=True)

    def _draw(self, size: int, view_radius: float, window: bool) -> np.ndarray:
        if self._road is None:
            raise UsageError("render() before reset(): call reset() first")
        if self._viewer is None:
            self._viewer = Viewer(size, view_radius, self.dt, window)
        return self._viewer.draw(self._road, self._ego)

    def close(self) -> None:
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
        self._road = self._ego = self._working = None
        self._states = [None] * self.pool.size
        self._last = None


def neighbours_and_ttc(
    road: Road, ego: Vehicle, position: RoutePosition, radius: float
) -> tuple[tuple[Neighbour, ...], float, float, float]:
    """The vehicles within ``radius`` (frame rows, world coordinates), the ego's TTC, and the bumper gap (m, inf
    without one) and closing speed (m/s) of the leader on its route lane (:attr:`Frame.leader_gap`).

    TTC: the leader on the ego's route lane (bumper gap over closing speed) and, for the other
    vehicles nearby, the time of closest approach at constant velocities when the predicted
    miss distance is under :data:`CONFLICT_DISTANCE` (the counterpart of SUMO's junction foes).
    """
    px, py = float(ego.position[0]), float(ego.position[1])
    evx, evy = float(ego.velocity[0]), float(ego.velocity[1])
    route_lane = position.target
    front, _rear = road.neighbour_vehicles(ego, position.lane_index)
    ttc, leader_gap, leader_closing = math.inf, math.inf, 0.0
    rows = []
    for v in road.vehicles:
        if v is ego:
            continue
        dx, dy = float(v.position[0]) - px, float(v.position[1]) - py
        distance = math.hypot(dx, dy)
        if distance > radius:
            continue
        vvx, vvy = float(v.velocity[0]), float(v.velocity[1])
        lane = v.lane
        s_v, lat_v = lane.local_coordinates(v.position)
        rows.append(
            (
                float(v.position[0]),
                -float(v.position[1]),
                vvx,
                -vvy,
                -float(lane.local_angle(v.heading, s_v)),
                -float(lat_v),
                distance,
                -float(v.heading),
            )
        )
        if v is front:
            s_e = route_lane.local_coordinates(ego.position)[0]
            s_f = route_lane.local_coordinates(v.position)[0]
            gap = s_f - s_e - (ego.LENGTH + v.LENGTH) / 2
            closing = float(ego.speed) - float(v.speed)
            if gap <= LEADER_LOOKAHEAD:
                leader_gap, leader_closing = max(0.0, gap), closing
            if closing > 1e-6:
                ttc = min(ttc, max(0.0, gap) / closing)
            continue
        wx, wy = vvx - evx, vvy - evy
        w2 = wx * wx + wy * wy
        if w2 < 1e-6:
            continue
        t_star = -(dx * wx + dy * wy) / w2
        if t_star <= 0:
            continue
        miss = math.hypot(dx + wx * t_star, dy + wy * t_star)
        if miss < CONFLICT_DISTANCE:
            # time until the bodies touch along the closing line, not until the centres meet
            ttc = min(ttc, max(0.0, t_star - ego.LENGTH / 2 / math.sqrt(w2)))
    rows.sort(key=nearest_first)
    return tuple(rows), ttc, leader_gap, leader_closing


def _highway_scenarios() -> list[str]:
    from sumo_env.scenarios import known_scenarios, load_scenario

    return [name for name in known_scenarios() if load_scenario(name).highway is not None]
