"""highway-env's own roads, built without its env, with the scenario's lanes and speed limits."""

from __future__ import annotations

import types
from typing import Any

import numpy as np
from highway_env.envs.highway_env import HighwayEnv
from highway_env.envs.merge_env import MergeEnv
from highway_env.envs.roundabout_env import RoundaboutEnv
from highway_env.road.road import Road, RoadNetwork

from sumo_env.scenarios import HighwayConfig

#: An edge of highway-env's road graph: (start node, end node).
Edge = tuple[str, str]
#: The nodes of RoundaboutEnv's ring.
RING_NODES = frozenset({"se", "ex", "ee", "nx", "ne", "wx", "we", "sx"})


def edge(text: str) -> Edge:
    """``"ser-ses"`` -> ``("ser", "ses")`` (the form scenario.toml and ``info["entry"]`` use)."""
    start, end = text.split("-")
    return start, end


def edge_name(e: Edge) -> str:
    return f"{e[0]}-{e[1]}"


class IndexedRoadNetwork(RoadNetwork):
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


class FastRoad(Road):
    """highway-env's Road, stepping the same vehicles to the same states with less work.

    * Collisions: highway-env tests every pair of vehicles on every step, each test starting with a
      distance check (``RoadObject._is_colliding``); here the distances of all pairs come from one
      numpy computation and only the pairs within that check's reach (plus :data:`COLLISION_SLACK`,
      so that rounding never drops a pair) go to highway-env's own test, in highway-env's order.
    * ``coordinates``: the lane coordinates of vehicles (``lane.local_coordinates(v.position)``)
      computed during one decision round, which many drivers ask for (:func:`lane_coordinates`);
      emptied as soon as vehicles have moved, and at the start of each round.
    """

    #: Metres added to the pre-check's reach before a pair is left out (the exact test decides the rest).
    COLLISION_SLACK = 1.0

    coordinates: dict[tuple[Any, Any], tuple[float, float]]

    def act(self) -> None:
        self.coordinates.clear()
        super().act()

    def step(self, dt: float) -> None:
        vehicles = self.vehicles
        if self.objects or len(vehicles) < 2:  # obstacles (none of our scenarios has any): highway-env's loop
            super().step(dt)
            self.coordinates.clear()
            return
        for vehicle in vehicles:
            vehicle.step(dt)
        self.coordinates.clear()
        positions = np.array([v.position for v in vehicles], dtype=float)
        half_diagonals = np.array([v.diagonal / 2 for v in vehicles])
        reach = np.array([v.speed * dt for v in vehicles]) + half_diagonals + self.COLLISION_SLACK
        deltas = positions[:, None, :] - positions[None, :, :]
        near = np.hypot(deltas[..., 0], deltas[..., 1]) <= reach[:, None] + half_diagonals[None, :]
        rows, cols = np.nonzero(np.triu(near, k=1))  # row-major: highway-env's order of pairs (i, j > i)
        for i, j in zip(rows.tolist(), cols.tolist(), strict=True):
            vehicles[i].handle_collisions(vehicles[j], dt)


def lane_coordinates(road: Road, lane: Any, vehicle: Any) -> tuple[float, float]:
    """``lane.local_coordinates(vehicle.position)``, computed once per decision round on a :class:`FastRoad`."""
    cache = getattr(road, "coordinates", None)
    if cache is None:
        return lane.local_coordinates(vehicle.position)
    key = (lane, vehicle)
    found = cache.get(key)
    if found is None:
        found = cache[key] = lane.local_coordinates(vehicle.position)
    return found


def build_road(task: HighwayConfig, rng: np.random.Generator) -> Road:
    """The road of ``task`` (highway-env's geometry), its lanes' speed limits set, indexed."""
    builder: Any
    if task.road == "roundabout":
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
        config["lanes_count"] = task.lanes
    holder = types.SimpleNamespace(np_random=rng, config=config)
    builder(holder)  # highway-env's own road geometry, built without an env (and its observation/reward)
    road: Road = holder.road
    for start, tos in road.network.graph.items():
        for end, lanes in tos.items():
            ring = task.road == "roundabout" and start in RING_NODES and end in RING_NODES
            if ring and task.ring_lanes == 1:
                tos[end] = lanes = [lanes[1]]  # one-lane ring: keep the outer lane, which the arms meet
            if ring:
                limit = task.ring_speed_limit
            else:
                limit = task.arm_speed_limit if task.road == "roundabout" else task.road_speed_limit
            for lane in lanes:
                lane.speed_limit = limit if limit is not None else lane.speed_limit
    road.network.__class__ = IndexedRoadNetwork
    road.network.build_index()
    road.__class__ = FastRoad
    road.coordinates = {}
    return road


def lanes_of(road: Road) -> list[Any]:
    """Every lane object of the road (shared, never copied, by the state pool's deep copies)."""
    return [lane for tos in road.network.graph.values() for lanes in tos.values() for lane in lanes]


def polyline(lane: Any, step: float = 2.0) -> np.ndarray:
    """Points along a lane's centre every ``step`` metres (highway-env coordinates)."""
    length = min(float(lane.length), 3000.0)
    return np.array([lane.position(s, 0.0) for s in np.linspace(0.0, length, max(2, int(length / step) + 1))])


def mirrored(points: np.ndarray) -> np.ndarray:
    """highway-env's screen coordinates (y down) -> the frames' world coordinates (y up)."""
    return points * np.array([1.0, -1.0])
