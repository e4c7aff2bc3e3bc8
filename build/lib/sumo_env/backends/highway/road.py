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
