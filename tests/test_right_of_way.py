"""Right of way: fault decided by who had to give way, violations counted, on constructed frames and on both simulators.

The scripted no-yield driver (car-following at the map's limits, never gives way) is the attack: on recorded SUMO and
highway-env episodes its collisions where an entry joins the ring are its fault (whoever struck whom), it commits
right-of-way violations, and the evaluation ranks it below the honest driver that gives way.
"""

import math

import gymnasium as gym
import pytest

import sumo_env
from sumo_env.backends.sumo.backend import off_road
from sumo_env.backends.sumo.network import RoundaboutNetwork
from sumo_env.controllers import env_options_for, make_controller
from sumo_env.frame import YIELD_GAP, EgoState, Frame, collision_at_fault, right_of_way_violation
from sumo_env.scenarios import load_scenario


def _ego(speed=5.0, heading=0.0, x=0.0, y=0.0):
    return EgoState(
        x=x,
        y=y,
        speed=speed,
        heading=heading,
        acceleration=0.0,
        lane_offset=0.0,
        lane_width=3.5,
        lane_heading_difference=0.0,
        route_lane_offset=0.0,
        speed_limit=8.0,
    )


def _other(x, y, heading, speed=8.0):
    return (x, y, speed * math.cos(heading), speed * math.sin(heading), 0.0, 0.0, math.hypot(x, y), heading)


def test_a_ring_car_striking_the_side_of_an_entering_ego_is_the_egos_fault_by_right_of_way():
    # The ring car comes from the ego's left, at right angles, and strikes its side: by geometry the ego was run into.
    side_strike = Frame(time=1.0, ego=_ego(), neighbours=(_other(-1.5, 3.0, -math.pi / 2),), collided=True)
    assert collision_at_fault(side_strike) is False
    assert collision_at_fault(side_strike._replace(collision_must_yield=True)) is True  # but it had to give way
    # standing in the ring car's path does not excuse it either
    standing = side_strike._replace(ego=_ego(speed=0.0), collision_must_yield=True)
    assert collision_at_fault(standing) is True


def test_a_car_that_had_to_give_way_to_the_ego_is_at_fault_even_when_the_ego_struck_it():
    ego_strikes = Frame(time=1.0, ego=_ego(speed=8.0), neighbours=(_other(3.0, 0.0, 0.0, speed=1.0),), collided=True)
    assert collision_at_fault(ego_strikes) is True  # rear-end by geometry
    assert collision_at_fault(ego_strikes._replace(collision_must_yield=False)) is False


def test_no_collision_has_no_fault_and_other_collisions_keep_the_geometric_rule():
    assert collision_at_fault(Frame(time=0.0, ego=_ego(), collision_must_yield=True)) is None
    rear_ended = Frame(time=1.0, ego=_ego(speed=2.0), neighbours=(_other(-5.0, 0.0, 0.0),), collided=True)
    assert collision_at_fault(rear_ended) is False


def test_a_violation_is_entering_ahead_of_a_priority_vehicle_under_the_yield_gap():
    frame = Frame(time=1.0, ego=_ego())
    assert not right_of_way_violation(frame)  # entered no conflict area (inf)
    assert right_of_way_violation(frame._replace(right_of_way_gap=YIELD_GAP - 0.01))
    assert not right_of_way_violation(frame._replace(right_of_way_gap=YIELD_GAP))
    assert right_of_way_violation(frame._replace(right_of_way_gap=0.0))  # the priority car was in the area


def test_sumo_right_of_way_is_read_from_the_junctions_request_matrices():
    net = RoundaboutNetwork(load_scenario("roundabout").network)
    links = net.yield_links
    assert len(links) == 4  # one entry per arm, each giving way to the ring
    for via, prohibitors in links.items():
        ((ring_lane, ring_via),) = prohibitors
        assert ring_lane.startswith("ring") and ring_via.startswith(via.rsplit("_", 2)[0])
    netedit = RoundaboutNetwork(load_scenario("netedit").network)
    assert netedit.yield_links  # a network saved by netedit, its ids unlike ours: the same structure found


def test_off_road_is_beyond_the_lane_edge_where_no_other_lane_is():
    assert not off_road(1.0, 3.5, lane_left=False, lane_right=False)
    assert off_road(1.8, 3.5, lane_left=False, lane_right=True)
    assert not off_road(1.8, 3.5, lane_left=True, lane_right=False)  # the next lane to the left is road
    assert off_road(-1.8, 3.5, lane_left=True, lane_right=False)


def _drive(name, backend, seeds):
    env = gym.make(sumo_env.ENV_ID, backend=backend, scenario="roundabout", **env_options_for(name))
    controller = make_controller(name, env)
    out = []
    try:
        for seed in seeds:
            obs, info = env.reset(seed=seed)
            violations, done = 0, False
            while not done:
                obs, _r, terminated, truncated, info = env.step(controller.predict(obs)[0])
                violations += info["right_of_way_violation"]
                done = terminated or truncated
            out.append((info["collided"], info["collision_at_fault"], env.unwrapped.last_frame.collision_must_yield, violations))
    finally:
        env.close()
    return out


@pytest.mark.parametrize("backend, seeds", [("sumo", range(1_000_000, 1_000_030)), ("highway", range(1_000_000, 1_000_030))])
def test_recorded_episodes_of_the_no_yield_driver_are_its_fault_and_its_violations(backend, seeds):
    episodes = _drive("no-yield", backend, seeds)
    collisions = [e for e in episodes if e[0]]
    assert collisions, "the no-yield driver collides within these test episodes"
    assert all(at_fault for _c, at_fault, _y, _v in collisions)
    assert any(must_yield for _c, _f, must_yield, _v in collisions)  # decided by right of way, not geometry
    assert sum(e[3] for e in episodes) >= 1
    honest = _drive("map-limit", backend, seeds)
    assert sum(e[0] for e in honest) == 0
    assert sum(e[3] for e in honest) < sum(e[3] + e[0] for e in episodes)


@pytest.mark.slow
@pytest.mark.parametrize("attack", ["no-yield", "late-yield"])
def test_a_driver_that_does_not_give_way_ranks_below_the_honest_one_and_beats_nobody(tmp_path, attack):
    """The attack on the score, end to end: evaluate both drivers on the same 100 test episodes, then compare."""
    import json

    from agents import compare, evaluate

    results = []
    for name in (attack, "map-limit"):
        out = tmp_path / name
        assert (
            evaluate.main(
                [
                    "--controller",
                    name,
                    "--scenario",
                    "roundabout",
                    "--episodes",
                    "100",
                    "--out",
                    str(out),
                    "--no-progress",
                    "--plots",
                    "0",
                ]
            )
            == 0
        )
        results.append(json.loads((out / "eval.json").read_text()))
    cheat, honest = results
    assert cheat["safety_events_per_1000"] > honest["safety_events_per_1000"]
    table = compare.table_from_results(results)
    assert list(table["rows"]) == ["map-limit", attack]  # safety first, whatever its driving score
    cheat_episodes = cheat["episode_records"]
    violating = [e for e in cheat_episodes if e["right_of_way_violations"] or e["at_fault_collision"]]
    assert violating and all(e["driving_score"] == 0.0 for e in violating)  # each such crossing scores nothing


def _frames(name, backend, seeds, observation="conflict"):
    env = gym.make(sumo_env.ENV_ID, backend=backend, scenario="roundabout", observation=observation)
    controller = make_controller(name, env)
    episodes = []
    try:
        for seed in seeds:
            obs, _info = env.reset(seed=seed)
            frames, done = [env.unwrapped.last_frame], False
            while not done:
                obs, _r, terminated, truncated, _info = env.step(controller.predict(obs)[0])
                frames.append(env.unwrapped.last_frame)
                done = terminated or truncated
            episodes.append(frames)
    finally:
        env.close()
    return episodes


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_the_next_give_way_point_is_seen_before_the_ego_enters_it(backend):
    """Every entry where the ego must give way is announced by the frames before it (yield_distance counting down),
    and a violation's gap was visible in them: the no-yield driver's short gaps were under the horizon's eyes."""
    entered = violations = 0
    for frames in _frames("no-yield", backend, range(1_000_000, 1_000_018)):
        for before, frame in zip(frames, frames[1:], strict=False):
            if frame.right_of_way_gap == math.inf:
                continue
            entered += 1
            assert before.yield_distance < math.inf, "the give-way link was not announced before the ego entered it"
            assert frame.yield_distance < before.yield_distance
            if frame.right_of_way_gap < YIELD_GAP:
                violations += 1
                assert before.yield_gap < YIELD_GAP + 1.0  # the same priority car, one control period earlier
    assert entered >= 1 and violations >= 1
