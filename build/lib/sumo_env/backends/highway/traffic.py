"""Human traffic on highway-env: IDM/MOBIL drivers entering with exponential headways.

Each entry spawns vehicles at the scenario's volume (veh/h per entry->exit pair, times the
env's ``demand_scale``) to a random exit; a vehicle leaves at the end of its exit edge,
when it leaves the road or when it crashes among humans. On straight roads the road can be
filled at random first (``initial_density``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from highway_env.road.road import Road
from highway_env.vehicle.behavior import IDMVehicle

from sumo_env.backends.highway.road import Edge, edge
from sumo_env.scenarios import HighwayConfig

#: Spawn only when no vehicle is this close to the spawn point (m).
SPAWN_CLEARANCE = 15.0
#: Drivers' desired speed before highway-env's IDM caps it at each lane's limit (m/s), times the speed factor.
DESIRED_SPEED = 20.0
#: Humans leave this close (m) to the end of their destination edge.
EXIT_MARGIN = 5.0


class Traffic:
    """The human demand of one scenario on highway-env (module docstring)."""

    def __init__(self, task: HighwayConfig, vehicles_per_hour: float):
        self.task = task
        self.rate = vehicles_per_hour / 3600.0
        self.entries: list[Edge] = [edge(e) for e in (task.human_entries or task.entries)]
        self.u_turns = {tuple(u.split("-")) for u in task.u_turns}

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
            add_human(road, rng, (entry[0], entry[1], lane_id), 0.0, exits[int(rng.integers(len(exits)))])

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
            add_human(road, rng, (entry[0], entry[1], lane_id), s, self.task.exits[0])

    @staticmethod
    def retire(road: Road, keep: Any) -> None:
        """Remove humans that reached their exit, left the road, or crashed among themselves (never ``keep``)."""
        kept = []
        for v in road.vehicles:
            if v is keep:
                kept.append(v)
                continue
            lane = v.lane
            s = lane.local_coordinates(v.position)[0] if lane is not None else 0.0
            done = v.lane_index[1] == getattr(v, "destination_node", None) and s > lane.length - EXIT_MARGIN
            if not (done or v.crashed):
                kept.append(v)
        road.vehicles[:] = kept

    @staticmethod
    def no_reversing(road: Road) -> None:
        """highway-env's IDM can brake a car to negative speeds (its MIN_SPEED is -40 m/s): stop it at 0."""
        for v in road.vehicles:
            if v.speed < 0.0:
                v.speed = 0.0


def add_human(road: Road, rng: np.random.Generator, lane_index: tuple, s: float, destination: str) -> None:
    """One IDM/MOBIL driver at ``s`` on ``lane_index``, bound for ``destination``, behaviour randomised."""
    lane = road.network.get_lane(lane_index)
    speed_factor = float(np.clip(rng.normal(1.0, 0.1), 0.8, 1.2))
    vehicle = IDMVehicle.make_on_lane(road, lane_index, longitudinal=s, speed=0.8 * lane.speed_limit)
    vehicle.target_speed = speed_factor * DESIRED_SPEED  # IDM caps it at each lane's speed limit
    vehicle.plan_route_to(destination)
    vehicle.randomize_behavior()
    vehicle.destination_node = destination
    road.vehicles.append(vehicle)
