"""Simulator fidelity: a TTC without blind spots, the same TTC at contact on both backends, and
highway-env's human drivers that see a stopped ego and give way at the roundabout's entries."""

import math

import gymnasium as gym
import numpy as np
import pytest

import sumo_env
from sumo_env.controllers import LaneFollower
from sumo_env.frame import EgoState, path_ttc


def _ego(**kw):
    values = dict(
        x=0.0,
        y=0.0,
        speed=10.0,
        heading=0.0,
        acceleration=0.0,
        lane_offset=0.0,
        lane_width=3.5,
        lane_heading_difference=0.0,
        route_lane_offset=0.0,
        speed_limit=13.9,
    )
    values.update(kw)
    return EgoState(**values)


def _row(x, y, vx, vy, heading):
    return (x, y, vx, vy, 0.0, 0.0, math.hypot(x, y), heading)


def test_path_ttc_sees_a_car_ahead_on_another_lane_of_a_diverging_junction():
    # 12 m ahead (7 m bumper gap), 1.2 m to the right, turning off 25 degrees at 4 m/s; the ego at 10 m/s
    turning = _row(12.0, -1.2, 4 * math.cos(-0.44), 4 * math.sin(-0.44), -0.44)
    assert path_ttc(_ego(), (turning,)) == pytest.approx(7.0 / (10.0 - 4 * math.cos(-0.44)))
    assert path_ttc(_ego(), (_row(4.0, 0.5, 0.0, 0.0, 0.0),)) == 0.0  # bodies touch


def test_path_ttc_ignores_cars_beside_behind_across_or_pulling_away():
    rows = (
        _row(10.0, 3.5, 0.0, 0.0, 0.0),  # next lane
        _row(-10.0, 0.0, 5.0, 0.0, 0.0),  # behind
        _row(14.0, 1.0, 0.0, 0.0, math.radians(80)),  # waiting at an entry the ego drives past
        _row(20.0, 0.0, 12.0, 0.0, 0.0),  # ahead but faster
    )
    assert math.isinf(path_ttc(_ego(), rows))


@pytest.mark.parametrize("target_speed, seed", [(14.0, 1_000_041), (12.0, 1_000_087)])
def test_sumo_ttc_is_small_before_a_collision_at_an_exit_split(target_speed, seed):
    """Replays of two rear-end collisions where the car ahead had moved onto the exit lane (found by
    the 14 and 12 m/s lane follower): before the fix the TTC read infinity and 1.14 s (from a car
    47 m ahead) on the step before the contact."""
    env = gym.make(sumo_env.ENV_ID, scenario="roundabout")
    try:
        policy = LaneFollower(env.unwrapped.config, target_speed=target_speed)
        obs, _ = env.reset(seed=seed)
        ttcs = []
        while True:
            obs, _, terminated, truncated, info = env.step(policy.predict(obs)[0])
            ttcs.append(info["ttc"])
            if terminated or truncated:
                break
    finally:
        env.close()
    assert info["collided"]
    assert ttcs[-1] == 0.0 and ttcs[-2] < 1.5


@pytest.mark.parametrize("backend, scenario, seed", [("sumo", "roundabout", 1_000_041), ("highway", "roundabout", 7)])
def test_ttc_is_zero_on_contact_on_both_backends(backend, scenario, seed):
    env = gym.make(sumo_env.ENV_ID, backend=backend, scenario=scenario)
    try:
        policy = LaneFollower(env.unwrapped.config, target_speed=14.0, yield_time=0.0)
        obs, _ = env.reset(seed=seed)
        while True:
            obs, reward, terminated, truncated, info = env.step(policy.predict(obs)[0])
            if terminated or truncated:
                break
    finally:
        env.close()
    assert info["collided"] and info["ttc"] == 0.0 and info["rewards"]["ttc"] == -5.0


def _highway_env():
    return gym.make(sumo_env.ENV_ID, backend="highway", scenario="roundabout", demand_scale=0.0)


def test_a_human_driver_stops_behind_a_stopped_ego_on_an_entry_arm():
    from sumo_env.backends.highway.traffic import add_human

    env = _highway_env()
    try:
        _, info = env.reset(seed=0, options={"route": ("ser-ses", "nxr")})
        backend = env.unwrapped.backend
        road, ego = backend._road, backend._ego
        add_human(road, np.random.default_rng(0), ("ser", "ses", 0), 0.0, "exr")  # 44.5 m behind the ego
        follower = road.vehicles[-1]
        follower.speed = 12.0
        closest = math.inf
        for _ in range(30):  # 15 s of full braking: the ego stands still
            *_, terminated, truncated, info = env.step(np.array([-1.0, 0.0], dtype=np.float32))
            closest = min(closest, float(np.linalg.norm(follower.position - ego.position)))
            assert not info["collided"]
    finally:
        env.close()
    assert follower.speed < 0.5 and 5.0 < closest < 15.0  # stopped behind the ego, at a driver's distance


def test_a_human_driver_sees_a_car_past_the_end_of_its_lane_segment():
    from sumo_env.backends.highway.traffic import add_human

    env = _highway_env()
    try:
        env.reset(seed=0, options={"route": ("ser-ses", "nxr")})
        road = env.unwrapped.backend._road
        rng = np.random.default_rng(0)
        arm = road.network.get_lane(("ser", "ses", 0))
        add_human(road, rng, ("ser", "ses", 0), arm.length - 8.0, "nxr")
        add_human(road, rng, ("ses", "se", 0), 6.0, "nxr")  # on the next segment, 14 m ahead
        behind, ahead = road.vehicles[-2:]
        front, gap = behind.leader_on_route(behind.lane_index)
        assert front is ahead and gap == pytest.approx(14.0, abs=0.5)
        stock, _ = road.neighbour_vehicles(behind, behind.lane_index)  # highway-env's own search misses it
        assert stock is not ahead
    finally:
        env.close()


def test_a_human_driver_gives_way_at_an_entry_to_a_car_on_the_ring():
    from sumo_env.backends.highway.traffic import STOP_LINE, add_human

    env = _highway_env()
    try:
        env.reset(seed=0, options={"route": ("ner-nes", "wxr")})
        road = env.unwrapped.backend._road
        rng = np.random.default_rng(1)
        entry = road.network.get_lane(("ses", "se", 0))
        add_human(road, rng, ("ses", "se", 0), 2.0, "exr")
        waiting = road.vehicles[-1]
        ring = road.network.get_lane(("sx", "se", 0))
        add_human(road, rng, ("sx", "se", 0), ring.length - 12.0, "nxr")  # 12 m before the merge point
        circulating = road.vehicles[-1]
        circulating.speed = 8.0
        front, gap = waiting.leader_on_route(waiting.lane_index)
        stop_at = 2.0 + gap - waiting.DISTANCE_WANTED  # where IDM brings the car's centre to rest on the entry lane
        assert front is STOP_LINE and 2.0 < stop_at < entry.length - waiting.LENGTH / 2
        road.vehicles.remove(circulating)
        front, _ = waiting.leader_on_route(waiting.lane_index)
        assert front is not STOP_LINE  # a free ring: no reason to stop
    finally:
        env.close()


def test_the_highway_backends_fast_paths_equal_highway_envs_own_to_the_last_bit():
    """FastRoad.step (the collision pre-check over all pairs at once) and HumanDriver's scalar-clip steering and
    IDM acceleration give exactly what highway-env's Road.step, ControlledVehicle.steering_control and
    IDMVehicle.acceleration give, over 60 s of the roundabout's traffic at twice its demand."""
    from highway_env.road.road import Road
    from highway_env.vehicle.behavior import IDMVehicle
    from highway_env.vehicle.controller import ControlledVehicle

    from sumo_env.backends.highway.road import FastRoad
    from sumo_env.backends.highway.traffic import add_human

    def traffic(fast: bool):
        env = gym.make(sumo_env.ENV_ID, backend="highway", scenario="roundabout", demand_scale=2.0)
        backend = env.unwrapped.backend
        backend.restart(3)
        road = backend._working
        assert isinstance(road, FastRoad)
        if not fast:
            road.__class__ = Road  # highway-env's own step (the drivers' coordinates then go uncached)
            del road.coordinates
        states, checked = [], 0
        for step in range(600):
            backend.traffic.spawn(road, backend._rng, backend.dt)
            if step == 100:  # two cars 4 m apart on the ring: they touch, which only the exact test sees
                destination = road.vehicles[0].destination_node
                for s in (20.0, 24.0):
                    add_human(road, np.random.default_rng(0), ("se", "ex", 0), s, destination)
            if fast:
                road.coordinates.clear()
                for v in road.vehicles:
                    lane = v.target_lane_index
                    assert v.steering_control(lane) == ControlledVehicle.steering_control(v, lane)
                    front = getattr(v, "_front", None)
                    assert v.acceleration(v, front) == IDMVehicle.acceleration(v, v, front)
                    checked += 1
            road.act()
            road.step(backend.dt)
            states.append([(*v.position, v.heading, v.speed, v.crashed) for v in road.vehicles])
            backend.traffic.no_reversing(road)
            backend.traffic.retire(road, keep=None)  # crashed humans leave
        env.close()
        return states, checked

    fast, checked = traffic(True)
    stock, _ = traffic(False)
    assert checked > 3000 and max(len(s) for s in fast) > 10
    assert any(crashed for state in fast for *_, crashed in state)
    assert fast == stock


@pytest.mark.parametrize("backend, seed", [("sumo", 2), ("highway", 0)])
def test_following_gap_row_reads_the_queue_the_ttc_cannot_see_while_the_ego_stands(backend, seed):
    """At twice the demand the lane follower queues at an entry: standing behind a car, the frame's TTC has
    nothing closing in, while the "following-gap" row reads the leader's bumper gap (docs/lab-notes.md, 28)."""
    env = gym.make(sumo_env.ENV_ID, backend=backend, scenario="roundabout", observation="following-gap", demand_scale=2.0)
    try:
        policy = LaneFollower(env.unwrapped.config)
        obs, _ = env.reset(seed=seed)
        queued = []
        while True:
            obs, _, terminated, truncated, _ = env.step(policy.predict(obs)[0])
            assert 0.0 <= obs[3][3] <= 1.0
            if abs(obs[0][3]) < 0.01 and obs[3][3] < 0.5:  # standing, a leader within 10 m
                queued.append(obs[3].copy())
            if terminated or truncated:
                break
    finally:
        env.close()
    assert queued
    if backend == "sumo":
        assert any(row[1] == 1.0 and row[2] == 0.0 for row in queued)  # the TTC columns: nothing closes in
