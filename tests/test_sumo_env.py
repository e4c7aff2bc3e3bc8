"""The SUMO roundabout env on real SUMO (libsumo): API contracts, determinism, driving."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import sumo_env
from sumo_env.controllers import LaneFollower, Reckless
from sumo_env.errors import ConfigError, ScenarioError
from sumo_env.scenarios import known_scenarios


def _make(**options):
    return gym.make(sumo_env.ENV_ID, **options)


def _rollout(env, policy, seed, max_steps=10_000, options=None):
    obs, info = env.reset(seed=seed, options=options)
    trace = [obs]
    rewards = []
    for _ in range(max_steps):
        action, _ = policy.predict(obs)
        obs, reward, terminated, truncated, info = env.step(action)
        trace.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            break
    return np.array(trace), np.array(rewards), info, terminated


@pytest.mark.parametrize("scenario", sorted(known_scenarios()))
def test_check_env_gymnasium_and_sb3(scenario):
    env = _make(scenario=scenario)
    try:
        gym_check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(env.unwrapped, warn=True)
    finally:
        env.close()


def test_same_seed_same_episode_different_seed_differs():
    env = _make(scenario="tiny")
    try:
        policy = LaneFollower(env.unwrapped.config)
        first = _rollout(env, policy, seed=11)
        # libsumo runs one simulation per process: a second env asking for it explicitly is refused
        with pytest.raises(ConfigError, match="one simulation per process"):
            _make(scenario="tiny", sumo_interface="libsumo").reset(seed=11)
        env.reset(seed=5)  # other episodes in between change nothing
        again = _rollout(env, policy, seed=11)
        other = _rollout(env, policy, seed=12)
    finally:
        env.close()
    np.testing.assert_array_equal(first[0], again[0])
    np.testing.assert_array_equal(first[1], again[1])
    assert first[0].shape != other[0].shape or not np.array_equal(first[0], other[0])


def test_same_seed_same_episode_in_a_fresh_env():
    actions = [np.array([0.4, 0.1]), np.array([-0.2, -0.3])] * 15
    results = []
    for _ in range(2):
        env = _make(scenario="tiny")
        obs, _ = env.reset(seed=3)
        out = [obs]
        for a in actions:
            obs, reward, terminated, truncated, _ = env.step(a)
            out.append(np.append(obs.ravel(), reward))
            if terminated or truncated:
                break
        env.close()
        results.append(out)
    assert len(results[0]) == len(results[1])
    for a, b in zip(results[0], results[1], strict=True):
        np.testing.assert_array_equal(a, b)


def test_unseeded_resets_vary_traffic_and_route():
    env = _make(scenario="roundabout")
    try:
        env.reset(seed=0)
        seen = {tuple(env.reset()[1]["route"]) for _ in range(12)}
    finally:
        env.close()
    assert len(seen) > 3


def test_lane_follower_completes_one_lane_roundabout():
    env = _make(scenario="roundabout")
    try:
        policy = LaneFollower(env.unwrapped.config)
        outcomes = [_rollout(env, policy, seed)[2] for seed in range(20)]
    finally:
        env.close()
    successes = sum(info["is_success"] for info in outcomes)
    assert sum(info["collided"] for info in outcomes) <= 2
    assert successes >= 18, [(i, o["collided"], o["arrived"], o["time"]) for i, o in enumerate(outcomes)]


def test_reckless_driver_collides_and_it_is_reported_in_the_same_step():
    env = _make(scenario="roundabout", sumo_safety=False)
    try:
        collisions = 0
        for seed in range(5):
            _, _, info, terminated = _rollout(env, Reckless(), seed)
            if info["collided"]:
                collisions += 1
                assert terminated
                # the simulation has not moved on since the collision: SUMO still lists it now
                sim = env.unwrapped.backend._sim
                assert any("ego" in (c.collider, c.victim) for c in sim.simulation.getCollisions())
    finally:
        env.close()
    assert collisions >= 4


def test_sumo_safety_on_prevents_reckless_crashes():
    env = _make(scenario="roundabout", sumo_safety=True)
    try:
        outcomes = [_rollout(env, Reckless(), seed)[2] for seed in range(5)]
    finally:
        env.close()
    assert sum(o["collided"] for o in outcomes) <= 1


def test_fixed_route_and_unreachable_route():
    env = _make(scenario="roundabout")
    try:
        _, info = env.reset(seed=0, options={"route": ("in0", "out2")})
        assert info["route"] == ("in0", "ring0", "ring1", "out2")
        with pytest.raises(ScenarioError, match="no route from entry 'in0' to exit 'in1'"):
            env.reset(seed=0, options={"route": ("in0", "in1")})
    finally:
        env.close()


def test_wrong_lane_on_two_lane_ring_ends_episode():
    """Staying on the inner ring lane up to the exit cannot continue the route."""
    env = _make(scenario="roundabout2")
    try:
        obs, info = env.reset(seed=2, options={"route": ("in1", "out0")})
        policy = LaneFollower(env.unwrapped.config)
        terminated = truncated = False
        while not (terminated or truncated):
            action, _ = policy.predict(obs)
            # steer left onto the inner lane once on the ring, then hold the lane
            lane = env.unwrapped.backend._sim.vehicle.getLaneID("ego")
            action[1] = -1.0 if lane.startswith("ring1_0") else 0.0
            obs, _, terminated, truncated, info = env.step(action)
    finally:
        env.close()
    assert info["wrong_lane"] and terminated and not info["collided"]


def test_traci_interface_matches_libsumo():
    actions = [np.array([0.3, 0.0])] * 20
    traces = []
    for interface in ("libsumo", "traci"):
        env = _make(scenario="tiny", sumo_interface=interface)
        obs, _ = env.reset(seed=4)
        trace = [obs]
        for a in actions:
            obs, *_ = env.step(a)
            trace.append(obs)
        env.close()
        traces.append(np.array(trace))
    np.testing.assert_allclose(traces[0], traces[1], atol=1e-5)


def test_nan_action_on_sumo_is_refused_and_episode_continues():
    env = _make(scenario="tiny")
    try:
        env.reset(seed=0)
        with pytest.raises(sumo_env.ActionError, match="finite"):
            env.step(np.array([np.nan, 0.0], dtype=np.float32))
        env.step(np.array([0.0, 0.0], dtype=np.float32))
    finally:
        env.close()


def test_unseeded_resets_move_the_traffic_pool_on():
    """Training meets ever newer traffic, not the same few warm-up states again and again."""
    env = _make(scenario="tiny")
    try:
        env.reset(seed=0)
        backend = env.unwrapped.backend
        first_pool_end = backend._ego.t0
        starts = []
        for _ in range(16):
            env.reset()
            starts.append(backend._ego.t0)
    finally:
        env.close()
    warmup = env.unwrapped.scenario.episode.warmup
    initial_latest = warmup + 3 * 5.0  # the last of the 4 states saved after the warm-up
    assert first_pool_end <= initial_latest + 0.2
    assert max(starts) > initial_latest + 5.0


def test_a_second_env_in_the_process_runs_through_traci_and_drives_the_same_episode():
    first = _make(scenario="tiny")
    try:
        policy = LaneFollower(first.unwrapped.config)
        on_libsumo = _rollout(first, policy, seed=4)
        with pytest.warns(UserWarning, match="runs SUMO through traci"):
            second = _make(scenario="tiny")
            try:
                on_traci = _rollout(second, policy, seed=4)
                assert second.unwrapped.backend.interface == "traci"
            finally:
                second.close()
        assert first.unwrapped.backend.interface == "libsumo"
    finally:
        first.close()
    np.testing.assert_array_equal(on_libsumo[0], on_traci[0])
    np.testing.assert_array_equal(on_libsumo[1], on_traci[1])
