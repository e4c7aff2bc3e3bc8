"""highway-env backend: the same frames as the SUMO backend, from highway-env's road and vehicles.

Only this module imports ``highway_env``. It builds highway-env's own road networks
(roundabout, highway, merge), fills them with highway-env IDM vehicles, and drives the
ego as a highway-env kinematic ``Vehicle`` (bicycle model). It never calls highway-env's
``step``: neither its pandas-based Kinematics observation nor its rewards (which crash
with ``ContinuousAction`` in highway-env 1.12.1) are used.

**Frame conventions.** highway-env's y axis points down (screen coordinates), so every
position, heading and lateral quantity is mirrored (``y -> -y``) into the frames' world
frame: headings counter-clockwise from +x, lateral offsets positive to the left, traffic
on the roundabout turning counter-clockwise, exactly as on SUMO.

**Action semantics** (:mod:`sumo_env.action`): ``Command.lateral_speed`` is a lateral
speed relative to the ego's route lane. A small controller turns it into a steering
angle: it aims the course (the direction of travel: heading plus the bicycle model's
slip angle, asin(curvature * L / 2) on the lane's curve) at
``lane heading + asin(lateral speed / speed)``, asks for the lane's curvature times the
speed plus the heading error over 0.3 s as yaw rate, and inverts the bicycle model for
the steering angle. lane_heading_difference is the course relative to
the lane, as on SUMO (atan2(lateral speed, speed)). ``steering_mode="angle"``
restores highway-env's native semantics (steering = wheel angle, +1 = pi/4 to the right).

**Scenarios** (same names as the SUMO scenarios where both exist):

* ``roundabout``: highway-env's roundabout with the ring reduced to its outer lane
  (radius 24 m), arm speed 13.89 m/s and ring 8.33 m/s as in SUMO's ``roundabout``;
  the ego starts 100 m before the ring on a random arm with a random exit.
* ``roundabout2``: highway-env's stock two-lane ring (radii 20 and 24 m).
* ``highway``: highway-env's straight road, 3 lanes at 20 m/s; reach 400 m ahead.
* ``merge``: highway-env's merge; the ego starts on the on-ramp and must join the main
  road before its lane ends at an obstacle, then reach the end.

Human traffic: IDM/MOBIL vehicles enter at every entry with exponential headways at the
SUMO scenario's volume (veh/h per entry->exit pair), are removed at their exit, and a
warm-up fills the road before the ego enters. Resets restore a deep copy of a warmed-up
road (the counterpart of SUMO's saveState/loadState), and every few resets the newest
one is simulated on in place of the oldest; a seeded reset re-warms.

**TTC**: the leader on the ego's route lane (gap over closing speed) and, for the other
vehicles nearby, the time of closest approach at constant velocities when the predicted
miss distance is under a vehicle width (the counterpart of SUMO's junction foes).
"""

from __future__ import annotations

import copy
import dataclasses
import math
import types
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from highway_env.envs.highway_env import HighwayEnv
from highway_env.envs.merge_env import MergeEnv
from highway_env.envs.roundabout_env import RoundaboutEnv
from highway_env.road.road import Road, RoadNetwork
from highway_env.vehicle.behavior import IDMVehicle
from highway_env.vehicle.kinematics import Vehicle

from sumo_env.action import Command, integrate_speed
from sumo_env.backends.base import POOL_REFRESH_EVERY, STATE_POOL_SIZE, STATE_POOL_SPACING, WRONG_LANE_HORIZON
from sumo_env.config import EnvConfig
from sumo_env.errors import ScenarioError
from sumo_env.frame import EgoState, Frame, Neighbour, nearest_first
from sumo_env.render import RoadGeometry, VehicleBox
from sumo_env.scenarios import EpisodeConfig, Scenario, TrafficConfig, known_scenarios, load_scenario

#: Steering-angle limit of highway-env's ContinuousAction (rad).
MAX_STEERING_ANGLE = math.pi / 4
#: Heading-error time constant of the lateral controller (s).
HEADING_TIME_CONSTANT = 0.3
#: Spawn only when no vehicle is this close to the spawn point (m).
SPAWN_CLEARANCE = 15.0
#: Miss distance under which two vehicles' closest approach counts as a conflict (m).
CONFLICT_DISTANCE = 2.5

Edge = tuple[str, str]


@dataclass(frozen=True)
class HighwayScenario:
    """A task on one of highway-env's road networks."""

    name: str
    description: str
    road: str
    """'roundabout', 'roundabout2', 'highway' or 'merge': which highway-env road to build."""
    entries: tuple[Edge, ...]
    """First edges of the ego's possible routes (and of human demand)."""
    exits: tuple[str, ...]
    """Destination nodes (and the human demand's)."""
    ego_start: float
    """Longitudinal position of the ego on its first edge (m)."""
    u_turns: tuple[tuple[str, str], ...] = ()
    """(entry start node, exit node) pairs that leave by the arm they came in on."""
    goal_distance: float | None = None
    """Route length to drive (m); None = to the end of the last edge."""
    ego_entries: tuple[Edge, ...] | None = None
    """Entries the ego may use (default: all)."""
    human_entries: tuple[Edge, ...] | None = None
    """Entries of human demand (default: all)."""
    speed_limits: dict[str, float] = field(default_factory=dict)
    """'ring' / 'arm' / 'road' -> speed limit (m/s) set on the network's lanes."""
    initial_density: int = 0
    """Vehicles placed at random on a straight road before the warm-up (highway)."""
    warmup: float | None = None
    """Warm-up (s) in place of the scenario's: a road filled by ``initial_density`` needs little."""


_ROUNDABOUT = HighwayScenario(
    "roundabout",
    "highway-env roundabout, ring reduced to one lane (r = 24 m)",
    "roundabout",
    entries=(("ser", "ses"), ("eer", "ees"), ("ner", "nes"), ("wer", "wes")),
    exits=("sxr", "exr", "nxr", "wxr"),
    ego_start=44.5,  # 100 m before the ring, as on SUMO's roundabout
    u_turns=(("ser", "sxr"), ("eer", "exr"), ("ner", "nxr"), ("wer", "wxr")),
    speed_limits={"ring": 8.33, "arm": 13.89},
)
SCENARIOS = {
    "roundabout": _ROUNDABOUT,
    "roundabout2": dataclasses.replace(
        _ROUNDABOUT,
        name="roundabout2",
        description="highway-env's stock two-lane roundabout (r = 20 and 24 m)",
        road="roundabout2",
    ),
    "highway": HighwayScenario(
        "highway",
        "highway-env straight road, 3 lanes at 20 m/s: drive 400 m",
        "highway",
        (("0", "1"),),
        ("1",),
        ego_start=200.0,
        goal_distance=400.0,
        speed_limits={"road": 20.0},
        initial_density=30,
        warmup=5.0,
    ),  # fmt: skip
    "merge": HighwayScenario(
        "merge",
        "highway-env merge: join the main road from the on-ramp, then reach its end",
        "merge",
        (("j", "k"), ("a", "b")),
        ("d",),
        ego_start=30.0,
        ego_entries=(("j", "k"),),
        human_entries=(("a", "b"),),
        speed_limits={"road": 20.0},
    ),  # fmt: skip
}
#: Episode and demand defaults of the scenarios that have no SUMO counterpart yet.
_DEFAULT_META = {
    "highway": (TrafficConfig(vehicles_per_hour=0.0), EpisodeConfig(max_time=70.0, warmup=5.0)),
    "merge": (TrafficConfig(vehicles_per_hour=900.0), EpisodeConfig(max_time=70.0, warmup=20.0)),
}


def scenario_for(name: str) -> tuple[HighwayScenario, Scenario]:
    """The highway-env task and its metadata (shared with SUMO's scenario of the same name)."""
    if name not in SCENARIOS:
        raise ScenarioError(f"scenario {name!r} is not available on backend 'highway' (available: {', '.join(SCENARIOS)})")
    task = SCENARIOS[name]
    if name in known_scenarios():
        meta = load_scenario(name)
    else:
        traffic, episode = _DEFAULT_META[name]
        meta = Scenario(name=name, network=None, description=task.description, traffic=traffic, episode=episode)
    return task, meta


class _IndexedRoadNetwork(RoadNetwork):
    """highway-env's RoadNetwork with a bounding-box prefilter in ``get_closest_lane_index``.

    highway-env looks for every vehicle's lane among *all* lanes on every step, most of
    its step time; the boxes (each lane's extent plus a margin) leave only the lanes near
    the position to compare, with the same distance function, so the answer is unchanged
    (a position outside every box falls back to the full search).
    """

    MARGIN = 10.0

    def build_index(self) -> None:
        self._indexes, boxes = [], []
        for start, tos in self.graph.items():
            for end, lanes in tos.items():
                for i, lane in enumerate(lanes):
                    s = np.linspace(0.0, lane.length, max(2, int(lane.length / 5.0) + 2))
                    points = np.array([lane.position(v, 0.0) for v in s])
                    pad = lane.width_at(0.0) + self.MARGIN
                    boxes.append((*(points.min(axis=0) - pad), *(points.max(axis=0) + pad)))
                    self._indexes.append((start, end, i))
        self._boxes = np.array(boxes)

    def get_closest_lane_index(self, position: np.ndarray, heading: float | None = None) -> tuple:
        x, y = position[0], position[1]
        b = self._boxes
        inside = np.nonzero((b[:, 0] <= x) & (x <= b[:, 2]) & (b[:, 1] <= y) & (y <= b[:, 3]))[0]
        if len(inside) == 0:
            return super().get_closest_lane_index(position, heading)
        candidates = [self._indexes[i] for i in inside]
        return min(candidates, key=lambda idx: self.get_lane(idx).distance_with_heading(position, heading))


def _polyline(lane: Any, step: float = 2.0) -> np.ndarray:
    length = min(float(lane.length), 3000.0)
    return np.array([lane.position(s, 0.0) for s in np.linspace(0.0, length, max(2, int(length / step) + 1))])


def _mirrored(points: np.ndarray) -> np.ndarray:
    return points * np.array([1.0, -1.0])


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def _course(vehicle: Vehicle) -> float:
    """Direction of travel of highway-env's bicycle model: heading plus the slip angle of its steering."""
    return float(vehicle.heading) + math.atan(0.5 * math.tan(float(vehicle.action["steering"])))


def _build_road(task: HighwayScenario, rng: np.random.Generator) -> Road:
    builder: Any
    if task.road in ("roundabout", "roundabout2"):
        cls, builder = RoundaboutEnv, RoundaboutEnv._make_road
    elif task.road == "merge":
        cls, builder = MergeEnv, MergeEnv._make_road
    else:
        cls, builder = HighwayEnv, HighwayEnv._create_road
    config = cls.default_config()
    # highway-env's default: IDM drivers see leaders on their own lane segment only, so they can run
    # into a car waiting where an entry lane meets the ring. Turning connected lanes on was measured
    # worse (lane follower 10/20 arrivals instead of 16/20, cars braking backwards) and 2.5x slower.
    config["neighbour_vehicles_connected_lanes"] = False
    if task.road == "highway":
        config["lanes_count"] = 3
    holder = types.SimpleNamespace(np_random=rng, config=config)
    builder(holder)  # highway-env's own road geometry, built without an env (and its observation/reward)
    road: Road = holder.road
    graph = road.network.graph
    ring_nodes = {"se", "ex", "ee", "nx", "ne", "wx", "we", "sx"}
    for start, tos in graph.items():
        for end, lanes in tos.items():
            ring = start in ring_nodes and end in ring_nodes
            if task.road == "roundabout" and ring:
                tos[end] = lanes = [lanes[1]]  # one-lane ring: keep the outer lane, which the arms meet
            kind = "ring" if ring else ("arm" if task.road.startswith("roundabout") else "road")
            for lane in lanes:
                lane.speed_limit = task.speed_limits.get(kind, lane.speed_limit)
    road.network.__class__ = _IndexedRoadNetwork
    road.network.build_index()
    return road


class HighwayBackend:
    """A :class:`~sumo_env.backends.base.Backend` on highway-env (see module docstring)."""

    reference_point = (0.0, 0.0)

    def __init__(self, config: EnvConfig):
        self.config = config
        self.steering_mode = config.steering_mode
        self.task, self.scenario = scenario_for(str(config.scenario))
        self.dt = config.step_length
        self._rng = np.random.default_rng(0)
        self._pool: list[Road] = []
        self._road: Road | None = None
        self._ego: Vehicle | None = None
        self._done = True
        self._viewer: Any = None
        self._routes = self._ego_routes()
        self._episode: dict[str, Any] = {}
        self._last: Frame | None = None

    # ---------------------------------------------------------------- routes
    def _ego_routes(self) -> list[tuple[Edge, str]]:
        entries = self.task.ego_entries or self.task.entries
        return [(e, x) for e in entries for x in self.task.exits if (e[0], x) not in self.task.u_turns]

    def _route_edges(self, road: Road, entry: Edge, exit_node: str) -> list[Edge]:
        if entry[1] == exit_node:
            return [entry]
        nodes = road.network.shortest_path(entry[1], exit_node)
        if not nodes:
            raise ScenarioError(f"scenario {self.task.name} (highway): no route from {entry} to {exit_node!r}")
        return [entry, *zip(nodes[:-1], nodes[1:], strict=True)]

    def _continuing_lanes(self, road: Road, edge: Edge, next_edge: Edge | None) -> list[int]:
        """Lane ids of ``edge`` that lead on to ``next_edge`` (the closest ends to its starts)."""
        lanes = road.network.graph[edge[0]][edge[1]]
        if next_edge is None:
            return list(range(len(lanes)))
        nxt = road.network.graph[next_edge[0]][next_edge[1]]
        if len(nxt) == len(lanes):
            return list(range(len(lanes)))
        gaps = [min(np.linalg.norm(lane.position(lane.length, 0) - n.position(0, 0)) for n in nxt) for lane in lanes]
        best = min(gaps)
        return [i for i, g in enumerate(gaps) if g <= best + 0.5]

    # ---------------------------------------------------------------- traffic
    def _spawn_humans(self, road: Road, rng: np.random.Generator, dt: float) -> None:
        rate = self.scenario.traffic.vehicles_per_hour * self.config.demand_scale / 3600.0
        if rate <= 0:
            return
        for entry in self.task.human_entries or self.task.entries:
            exits = [x for x in self.task.exits if (entry[0], x) not in self.task.u_turns]
            lanes = road.network.graph[entry[0]][entry[1]]
            if rng.random() >= rate * len(exits) * dt:
                continue
            lane_id = int(rng.integers(len(lanes)))
            lane = lanes[lane_id]
            spot = lane.position(0.0, 0.0)
            if any(np.linalg.norm(v.position - spot) < SPAWN_CLEARANCE for v in road.vehicles):
                continue
            self._add_human(road, rng, (entry[0], entry[1], lane_id), 0.0, exits[int(rng.integers(len(exits)))])

    def _add_human(self, road: Road, rng: np.random.Generator, lane_index: tuple, s: float, destination: str) -> None:
        lane = road.network.get_lane(lane_index)
        speed_factor = float(np.clip(rng.normal(1.0, 0.1), 0.8, 1.2))
        vehicle = IDMVehicle.make_on_lane(road, lane_index, longitudinal=s, speed=0.8 * lane.speed_limit)
        vehicle.target_speed = speed_factor * 20.0  # IDM caps it at each lane's speed limit
        vehicle.plan_route_to(destination)
        vehicle.randomize_behavior()
        vehicle.destination_node = destination
        road.vehicles.append(vehicle)

    def _place_initial(self, road: Road, rng: np.random.Generator) -> None:
        """Straight roads: vehicles spread along the first edge around the ego's start."""
        entry = self.task.entries[0]
        lanes = road.network.graph[entry[0]][entry[1]]
        for _ in range(round(self.task.initial_density * self.config.demand_scale)):
            lane_id = int(rng.integers(len(lanes)))
            s = float(rng.uniform(0.0, self.task.ego_start + (self.task.goal_distance or 0.0)))
            spot = lanes[lane_id].position(s, 0.0)
            if any(np.linalg.norm(v.position - spot) < SPAWN_CLEARANCE for v in road.vehicles):
                continue
            self._add_human(road, rng, (entry[0], entry[1], lane_id), s, self.task.exits[0])

    def _retire(self, road: Road) -> None:
        """Remove humans that reached their exit, left the road, or crashed among themselves."""
        keep = []
        for v in road.vehicles:
            if v is self._ego:
                keep.append(v)
                continue
            lane = v.lane
            s = lane.local_coordinates(v.position)[0] if lane is not None else 0.0
            done = v.lane_index[1] == getattr(v, "destination_node", None) and s > lane.length - 5.0
            if not (done or v.crashed):
                keep.append(v)
        road.vehicles[:] = keep

    def _simulate(self, road: Road, rng: np.random.Generator, seconds: float) -> None:
        for _ in range(round(seconds / self.dt)):
            self._spawn_humans(road, rng, self.dt)
            road.act()
            road.step(self.dt)
            self._no_reversing(road)
            self._retire(road)

    @staticmethod
    def _no_reversing(road: Road) -> None:
        """highway-env's IDM can brake a car to negative speeds (its MIN_SPEED is -40 m/s): stop it at 0."""
        for v in road.vehicles:
            if v.speed < 0.0:
                v.speed = 0.0

    def _warm_up(self, seed: int) -> None:
        self._seed = seed
        self._rng = np.random.default_rng(seed)
        road = _build_road(self.task, np.random.default_rng(seed))
        self._lanes = [lane for tos in road.network.graph.values() for lanes in tos.values() for lane in lanes]
        self._place_initial(road, self._rng)
        warmup = self.task.warmup if self.task.warmup is not None else self.scenario.episode.warmup
        self._simulate(road, self._rng, warmup)
        self._pool = []
        for i in range(STATE_POOL_SIZE):
            if i:
                self._simulate(road, self._rng, STATE_POOL_SPACING)
            self._pool.append(self._copy(road))
        self._newest = len(self._pool) - 1
        self._unseeded_resets = 0

    def _advance_pool(self) -> None:
        """Simulate the newest pooled road on and keep it in place of the oldest (as on SUMO)."""
        road = self._copy(self._pool[self._newest])
        self._simulate(road, self._rng, STATE_POOL_SPACING)
        self._newest = (self._newest + 1) % len(self._pool)
        self._pool[self._newest] = road

    def _copy(self, road: Road) -> Road:
        memo: dict[int, Any] = {id(road.network): road.network}
        memo.update({id(lane): lane for lane in self._lanes})
        return copy.deepcopy(road, memo)

    # ---------------------------------------------------------------- episode
    def reset(self, seed: int | None, rng: np.random.Generator, route: tuple[str, str] | None = None) -> Frame:
        if not self._pool or seed is not None:
            self._warm_up(int(seed) if seed is not None else int(rng.integers(2**31 - 1)))
        else:
            self._unseeded_resets += 1
            if self._unseeded_resets % POOL_REFRESH_EVERY == 0:
                self._advance_pool()
        road = self._copy(self._pool[int(rng.integers(len(self._pool)))])
        road.np_random = np.random.default_rng(int(rng.integers(2**31 - 1)))
        self._rng = np.random.default_rng(int(rng.integers(2**31 - 1)))
        if route is None:
            entry, exit_node = self._routes[int(rng.integers(len(self._routes)))]
        else:
            # an entry as info["entry"] reports it ("ser-ses") or by its start node ("ser")
            entry = next((e for e in self.task.entries if route[0] in (e[0], f"{e[0]}-{e[1]}")), None)
            if entry is None:
                raise ScenarioError(f"scenario {self.task.name} (highway): unknown entry {route[0]!r}")
            exit_node = route[1]
        edges = self._route_edges(road, entry, exit_node)
        lane_ids = [self._continuing_lanes(road, e, n) for e, n in zip(edges, [*edges[1:], None], strict=True)]
        lanes = road.network.graph[entry[0]][entry[1]]
        lane_id = int(rng.integers(len(lanes))) if len(edges) == 1 else lane_ids[0][0]
        lane = lanes[lane_id]
        start = self.task.ego_start
        spot = lane.position(start, 0.0)
        road.vehicles[:] = [v for v in road.vehicles if np.linalg.norm(v.position - spot) > SPAWN_CLEARANCE]
        ego = Vehicle(road, spot, heading=lane.heading_at(start), speed=self.scenario.ego.depart_speed)
        road.vehicles.append(ego)
        self._road, self._ego, self._done = road, ego, False
        self._edges, self._lane_ids, self._edge_index = edges, lane_ids, 0
        lengths = [road.network.graph[e[0]][e[1]][0].length for e in edges]
        self._offsets = np.concatenate([[0.0], np.cumsum(lengths)])
        goal = self.task.goal_distance
        self._route_length = float(goal if goal is not None else self._offsets[-1] - start)
        self._start = start
        self._t = 0.0
        self._episode = {
            "entry": f"{entry[0]}-{entry[1]}",
            "exit": exit_node,
            "route": tuple(f"{a}-{b}" for a, b in edges),
            "simulator_seed": self._seed,
        }
        self._last = self._frame(collided=False, arrived=False, acceleration=0.0)
        return self._last

    def _route_lane(self) -> tuple[Any, float, float, bool, Any, tuple[float, float]]:
        """On the current route edge: (nearest lane, its longitudinal and lateral coordinates [highway-env
        sign], whether it continues the route, the nearest lane that does, that lane's coordinates)."""
        road, ego = self._road, self._ego
        while True:
            edge = self._edges[self._edge_index]
            lanes = road.network.graph[edge[0]][edge[1]]
            coords = [lane.local_coordinates(ego.position) for lane in lanes]
            here = min(range(len(lanes)), key=lambda i: abs(coords[i][1]))
            if self._edge_index + 1 < len(self._edges):
                # move on to the next edge past this lane's end, or once its lanes are nearer (junction overlap)
                nxt = self._edges[self._edge_index + 1]
                ahead = [lane.local_coordinates(ego.position) for lane in road.network.graph[nxt[0]][nxt[1]]]
                nearer = any(0.0 <= s_n and abs(l_n) < abs(coords[here][1]) for s_n, l_n in ahead)
                if coords[here][0] > lanes[here].length or (nearer and coords[here][0] > lanes[here].length - 10.0):
                    self._edge_index += 1
                    continue
            break
        continuing = self._lane_ids[self._edge_index]
        target = here if here in continuing else min(continuing, key=lambda i: abs(coords[i][1]))
        s, lat = coords[here]
        return lanes[here], float(s), float(lat), here in continuing, lanes[target], coords[target]

    def step(self, command: Command) -> Frame:
        if self._done or self._last is None:
            raise RuntimeError("step() after the episode ended: call reset()")
        road, ego = self._road, self._ego
        speed0 = float(ego.speed)
        collided = reached = False
        for _ in range(self.config.substeps):
            target_speed = integrate_speed(float(ego.speed), command.acceleration, self.dt, self.config.max_speed)
            ego.action = {
                "acceleration": (target_speed - float(ego.speed)) / self.dt,
                "steering": self._steering(command),
            }
            self._spawn_humans(road, self._rng, self.dt)
            road.act()  # the ego keeps the action set above: Vehicle.act(None) changes nothing
            road.step(self.dt)
            self._t += self.dt
            collided = bool(ego.crashed)
            self._no_reversing(road)
            self._retire(road)
            reached = self._progress() >= self._route_length
            if collided or reached:
                break
        arrived = reached and not collided
        frame = self._frame(collided, arrived, acceleration=(float(ego.speed) - speed0) / self.config.control_period)
        self._last = frame
        self._done = collided or arrived or frame.wrong_lane
        return frame

    def _progress(self) -> float:
        lane, s, _lat, _cont, _t, _tc = self._route_lane()
        return float(self._offsets[self._edge_index] + s - self._start)

    def _steering(self, command: Command) -> float:
        ego = self._ego
        if self.steering_mode == "angle":
            return float(command.steering) * MAX_STEERING_ANGLE  # +1 = right, as in highway-env's screen frame
        _lane, _s, _lat, _cont, target, (s_t, _lat_t) = self._route_lane()
        speed = max(float(ego.speed), 0.5)
        # our lateral speed is left-positive in the mirrored frame: to the right (+) in highway-env's
        relative = math.asin(max(-0.9, min(0.9, -command.lateral_speed / speed)))
        lane_heading = target.heading_at(s_t)
        ds = 0.5
        curvature = _wrap(target.heading_at(s_t + ds) - target.heading_at(s_t - ds)) / (2 * ds)
        # The course (direction of travel) is the heading plus the bicycle model's slip angle, which on the
        # lane's curve is asin(curvature * L / 2): aim the heading that much short of the wanted course.
        slip = math.asin(max(-1.0, min(1.0, curvature * ego.LENGTH / 2)))
        error = _wrap(lane_heading + relative - slip - float(ego.heading))
        yaw_rate = speed * curvature + error / HEADING_TIME_CONSTANT  # follow the lane's curve, then the heading
        beta = math.asin(max(-1.0, min(1.0, yaw_rate * (ego.LENGTH / 2) / speed)))
        delta = math.atan(2 * math.tan(beta))
        return max(-MAX_STEERING_ANGLE, min(MAX_STEERING_ANGLE, delta))

    def _frame(self, collided: bool, arrived: bool, acceleration: float) -> Frame:
        ego = self._ego
        lane, s, lat, continues, target, (s_t, lat_t) = self._route_lane()
        speed = float(ego.speed)
        heading_difference = -float(lane.local_angle(_course(ego), s))
        lane_width = float(lane.width_at(s))
        x, y = float(ego.position[0]), -float(ego.position[1])
        ego_state = EgoState(
            x=x, y=y, speed=speed, heading=-float(ego.heading), acceleration=acceleration,
            lane_offset=-lat, lane_width=lane_width, lane_heading_difference=heading_difference,
            route_lane_offset=-lat_t, speed_limit=float(lane.speed_limit),
        )  # fmt: skip
        progress = float(self._offsets[self._edge_index] + s - self._start)
        off_road = abs(lat) > lane_width  # more than a lane width from the nearest lane of the route
        wrong_lane = (not continues and lane.length - s < max(2.0, speed * WRONG_LANE_HORIZON)) or off_road
        neighbours, ttc = self._neighbours_and_ttc(target)
        return Frame(
            time=self._t, ego=ego_state, neighbours=neighbours, ttc=0.0 if collided else ttc,
            collided=collided, arrived=arrived, wrong_lane=bool(wrong_lane and not arrived),
            progress=min(progress, self._route_length), route_length=self._route_length,
        )  # fmt: skip

    def _neighbours_and_ttc(self, route_lane: Any) -> tuple[tuple[Neighbour, ...], float]:
        road, ego = self._road, self._ego
        radius = self.config.sensing_radius
        px, py = float(ego.position[0]), float(ego.position[1])
        evx, evy = float(ego.velocity[0]), float(ego.velocity[1])
        front, _rear = road.neighbour_vehicles(ego, self._current_lane_index(route_lane))
        ttc = math.inf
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
            rows.append((
                float(v.position[0]), -float(v.position[1]), vvx, -vvy,
                -float(lane.local_angle(v.heading, s_v)), -float(lat_v), distance,
            ))  # fmt: skip
            if v is front:
                s_e = route_lane.local_coordinates(ego.position)[0]
                s_f = route_lane.local_coordinates(v.position)[0]
                gap = s_f - s_e - (ego.LENGTH + v.LENGTH) / 2
                closing = float(ego.speed) - float(v.speed)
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
        return tuple(rows), ttc

    def _current_lane_index(self, route_lane: Any) -> tuple:
        edge = self._edges[self._edge_index]
        lanes = self._road.network.graph[edge[0]][edge[1]]
        return (edge[0], edge[1], lanes.index(route_lane))

    def episode_info(self) -> dict[str, Any]:
        return dict(self._episode)

    # ---------------------------------------------------------------- rendering
    def render_frame(self, size: int, view_radius: float, window: bool = False) -> np.ndarray | None:
        """A frame drawn by highway-env's own renderer, centred on the ego: offscreen (rgb_array) or,
        with ``window=True``, also shown in highway-env's pygame window (human mode; needs a display).

        Shows highway-env's screen frame (its y axis down), as highway-env itself does.
        """
        if self._road is None:
            return None
        if self._viewer is None:
            import os

            if not window:
                os.environ.setdefault("SDL_VIDEODRIVER", "offscreen")  # no display needed; "dummy" disables drawing
            from highway_env.envs.common.graphics import EnvViewer

            config = {
                "offscreen_rendering": not window, "screen_width": size, "screen_height": size,
                "scaling": size / (2.0 * view_radius), "centering_position": [0.5, 0.5], "render_agent": False,
                "simulation_frequency": round(1.0 / self.dt), "real_time_rendering": False,
            }  # fmt: skip
            self._viewer_env = types.SimpleNamespace(road=None, vehicle=None, config=config, observation_type=None)
            self._viewer = EnvViewer(self._viewer_env, config)
        self._viewer_env.road, self._viewer_env.vehicle = self._road, self._ego
        self._viewer.display()
        return self._viewer.get_image()

    def road_geometry(self) -> RoadGeometry:
        road = self._road if self._road is not None else self._pool[0]
        lanes = []
        for tos in road.network.graph.values():
            for lane_list in tos.values():
                for lane in lane_list:
                    lanes.append((_mirrored(_polyline(lane)), float(lane.width_at(0.0))))
        return RoadGeometry(lanes=lanes)

    def vehicle_boxes(self) -> list[VehicleBox]:
        if self._road is None:
            return []
        return [
            VehicleBox(float(v.position[0]), -float(v.position[1]), -float(v.heading), v.LENGTH, v.WIDTH, ego=v is self._ego)
            for v in self._road.vehicles
        ]

    def target_shape(self) -> np.ndarray | None:
        if self._road is None:
            return None
        last = self._edges[-1]
        return _mirrored(_polyline(self._road.network.graph[last[0]][last[1]][0]))

    def close(self) -> None:
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
        self._road = self._ego = None
        self._pool = []
