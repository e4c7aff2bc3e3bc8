"""The ego's route on highway-env's road graph, and where the ego is along it."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from highway_env.road.road import Road

from sumo_env.backends.highway.road import Edge
from sumo_env.errors import ScenarioError

#: Within this distance (m) of a lane's end the next edge's lanes may take over (junction overlap).
HANDOVER_DISTANCE = 10.0


class RoutePosition(NamedTuple):
    """Where the ego is on its current route edge (highway-env's coordinates and signs)."""

    lane: Any
    """The nearest lane of the current edge."""
    s: float
    """Longitudinal coordinate on ``lane`` (m)."""
    lateral: float
    """Lateral coordinate on ``lane`` (m, + = right in highway-env)."""
    continues: bool
    """``lane`` leads on along the route."""
    target: Any
    """The nearest lane of the current edge that continues the route (``lane`` itself when it does)."""
    target_s: float
    target_lateral: float
    lane_index: tuple[str, str, int]
    """highway-env's index of ``target``."""
    progress: float
    """Distance along the route since the ego's start (m)."""
    next_speed_limit: float
    """Speed limit of the route's next edge (its first continuing lane; this edge's on the last one)."""


def route_edges(road: Road, entry: Edge, exit_node: str, scenario: str) -> list[Edge]:
    """The edges from ``entry`` to ``exit_node`` (highway-env's shortest path) on ``scenario``'s road."""
    if entry[1] == exit_node:
        return [entry]
    nodes = road.network.shortest_path(entry[1], exit_node)
    if not nodes:
        raise ScenarioError(f"scenario {scenario} (highway): no route from {entry} to {exit_node!r}")
    return [entry, *zip(nodes[:-1], nodes[1:], strict=True)]


def continuing_lanes(road: Road, edge: Edge, next_edge: Edge | None) -> list[int]:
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


class RouteTracker:
    """Follows the ego along its route's edges: :meth:`update` once per simulation step, after it moved."""

    def __init__(self, road: Road, edges: list[Edge], start: float):
        self.road = road
        self.edges = edges
        self.lane_ids = [continuing_lanes(road, e, n) for e, n in zip(edges, [*edges[1:], None], strict=True)]
        lengths = [road.network.graph[e[0]][e[1]][0].length for e in edges]
        self.offsets = np.concatenate([[0.0], np.cumsum(lengths)])
        self.start = start
        """The ego's start on the first edge (m)."""
        self.edge_index = 0
        graph = road.network.graph
        limits = [float(graph[e[0]][e[1]][ids[0]].speed_limit) for e, ids in zip(edges, self.lane_ids, strict=True)]
        self._next_limits = [*limits[1:], limits[-1]]

    def update(self, position: np.ndarray) -> RoutePosition:
        """Move on to the next edge once past this lane's end (or once its lanes are nearer, in a junction's
        overlap), and say where ``position`` is."""
        graph = self.road.network.graph
        while True:
            edge = self.edges[self.edge_index]
            lanes = graph[edge[0]][edge[1]]
            coords = [lane.local_coordinates(position) for lane in lanes]
            here = min(range(len(lanes)), key=lambda i: abs(coords[i][1]))
            if self.edge_index + 1 < len(self.edges):
                nxt = self.edges[self.edge_index + 1]
                ahead = [lane.local_coordinates(position) for lane in graph[nxt[0]][nxt[1]]]
                nearer = any(0.0 <= s_n and abs(l_n) < abs(coords[here][1]) for s_n, l_n in ahead)
                length = lanes[here].length
                if coords[here][0] > length or (nearer and coords[here][0] > length - HANDOVER_DISTANCE):
                    self.edge_index += 1
                    continue
            break
        continuing = self.lane_ids[self.edge_index]
        target = here if here in continuing else min(continuing, key=lambda i: abs(coords[i][1]))
        s, lateral = coords[here]
        s_t, lat_t = coords[target]
        return RoutePosition(
            lane=lanes[here],
            s=float(s),
            lateral=float(lateral),
            continues=here in continuing,
            target=lanes[target],
            target_s=float(s_t),
            target_lateral=float(lat_t),
            lane_index=(edge[0], edge[1], target),
            progress=float(self.offsets[self.edge_index] + s - self.start),
            next_speed_limit=self._next_limits[self.edge_index],
        )
