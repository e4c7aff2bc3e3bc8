"""A fake backend: a straight one-lane road along +x with one scripted leader.

Kinematics are exact and simple, so env tests can predict every frame by hand.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from sumo_env.action import Command, integrate_speed
from sumo_env.frame import EgoState, Frame

LANE_WIDTH = 3.5
SPEED_LIMIT = 10.0
VEHICLE_LENGTH = 5.0


class FakeBackend:
    """Ego starts at x=0 with ``start_speed``; a leader starts ``leader_gap`` ahead at ``leader_speed``."""

    reference_point = (0.0, 0.0)

    def __init__(
        self,
        control_period: float = 0.5,
        route_length: float = 100.0,
        start_speed: float = 5.0,
        leader_gap: float | None = 30.0,
        leader_speed: float = 5.0,
        max_speed: float = 20.0,
    ):
        self.dt = control_period
        self.route_length = route_length
        self.start_speed = start_speed
        self.leader_gap = leader_gap
        self.leader_speed = leader_speed
        self.max_speed = max_speed
        self.commands: list[Command] = []
        self.seeds: list[int | None] = []
        self.closed = False

    def reset(self, seed: int | None, rng: np.random.Generator, route: tuple[str, str] | None = None) -> Frame:
        self.seeds.append(seed)
        self.t = 0.0
        self.x, self.offset, self.speed = 0.0, 0.0, self.start_speed
        self.leader_x = None if self.leader_gap is None else self.leader_gap + VEHICLE_LENGTH
        self.noise = float(rng.uniform(-0.1, 0.1))  # seeded: a different seed gives a different offset
        self.offset = self.noise
        return self._frame(acceleration=0.0, lateral_speed=0.0)

    def step(self, command: Command) -> Frame:
        self.commands.append(command)
        v0 = self.speed
        self.speed = integrate_speed(self.speed, command.acceleration, self.dt, self.max_speed)
        self.x += 0.5 * (v0 + self.speed) * self.dt
        self.offset = max(-LANE_WIDTH / 2, min(LANE_WIDTH / 2, self.offset + command.lateral_speed * self.dt))
        if self.leader_x is not None:
            self.leader_x += self.leader_speed * self.dt
        self.t += self.dt
        return self._frame((self.speed - v0) / self.dt, command.lateral_speed)

    def _frame(self, acceleration: float, lateral_speed: float) -> Frame:
        neighbours: tuple = ()
        ttc = math.inf
        collided = False
        if self.leader_x is not None:
            gap = self.leader_x - VEHICLE_LENGTH - self.x
            collided = gap <= 0
            if self.speed > self.leader_speed:
                ttc = max(0.0, gap) / (self.speed - self.leader_speed)
            neighbours = ((self.leader_x, 0.0, self.leader_speed, 0.0, 0.0, 0.0, self.leader_x - self.x, 0.0),)
        ego = EgoState(
            x=self.x,
            y=self.offset,
            speed=self.speed,
            heading=0.0,
            acceleration=acceleration,
            lane_offset=self.offset,
            lane_width=LANE_WIDTH,
            lane_heading_difference=math.atan2(lateral_speed, self.speed) if self.speed > 0 else 0.0,
            route_lane_offset=self.offset,
            speed_limit=SPEED_LIMIT,
        )
        return Frame(
            time=self.t,
            ego=ego,
            neighbours=neighbours,
            ttc=ttc,
            collided=collided,
            arrived=self.x >= self.route_length,
            progress=self.x,
            route_length=self.route_length,
        )

    def episode_info(self) -> dict[str, Any]:
        return {"entry": "start", "exit": "end", "route": ("road",)}

    def vehicle_count(self) -> int:
        return 1 + (self.leader_x is not None)

    def close(self) -> None:
        self.closed = True


class RegisteredFake(FakeBackend):
    """The fake backend as a registry entry would build it: ``cls(config, scenario)``."""

    def __init__(self, config: Any, scenario: Any):
        super().__init__(control_period=config.control_period, max_speed=config.max_speed)
