"""The documented values, stated literally (the paper's numbers, the docs' constants), and the behaviours a
published figure rests on: each test here failed under a small realistic mutation of the code."""

import math
import time

import gymnasium as gym
import numpy as np
import pytest
from fakes import FakeBackend

import sumo_env
from agents.ahp import RANDOM_INDEX, ahp_weights
from sumo_env import action
from sumo_env.config import EnvConfig
from sumo_env.env import DrivingEnv
from sumo_env.errors import ConfigError
from sumo_env.frame import EgoState, Frame
from sumo_env.observation import observe
from sumo_env.task import step_info

PAPER_W = np.array([0.4764, 0.2853, 0.1428, 0.0634, 0.0320])


def _perturbed(factor):
    """The consistent matrix of the paper's weights with A[collision][energy] scaled by ``factor``."""
    a = PAPER_W[:, None] / PAPER_W[None, :]
    a[0, 4] *= factor
    a[4, 0] = 1 / a[0, 4]
    return a


def test_ahp_consistency_cut_off_is_0_1_with_saatys_random_index_1_12():
    assert RANDOM_INDEX[5] == 1.12 and RANDOM_INDEX[3] == 0.58 and RANDOM_INDEX[4] == 0.90
    # lambda_max computed outside the code under test: CR = (lambda - 5) / 4 / 1.12
    accepted = ahp_weights(_perturbed(5.985))
    assert accepted.consistency_ratio == pytest.approx(0.0945, abs=5e-4)
    with pytest.raises(ConfigError, match=r"consistency ratio 0\.106 > 0\.1"):
        ahp_weights(_perturbed(6.571))


def test_throttle_maps_to_3_and_minus_6_metres_per_second_squared():
    assert action.to_command(np.array([1.0, 0.0])).acceleration == 3.0
    assert action.to_command(np.array([-1.0, 0.0])).acceleration == -6.0
    assert action.to_command(np.array([0.0, 1.0])).lateral_speed == -1.5  # +1 = 1.5 m/s to the right
    # through the env: half brake (-3 m/s^2) for one 0.5 s step from 5 m/s leaves 3.5 m/s
    env = DrivingEnv(backend=FakeBackend(start_speed=5.0, leader_gap=None))
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([-0.5, 0.0], dtype=np.float32))
    assert info["speed"] == pytest.approx(5.0 - 3.0 * 0.5) and info["acceleration"] == pytest.approx(-3.0)


def test_a_target_speed_throttle_is_a_share_of_the_lanes_limit_tracked_within_the_acceleration_limits():
    from fakes import SPEED_LIMIT

    from sumo_env.reward import comfort_reward

    base = action.to_command(np.array([0.0, 0.4]))
    command = action.target_speed_command(base, 1.0, 8.0, 10.0, 20.0, 0.5)  # +1: the limit, from 8 m/s in 0.5 s
    assert command.acceleration == pytest.approx(3.0) and command.lateral_speed == base.lateral_speed
    assert action.target_speed_command(base, 0.0, 4.0, 10.0, 20.0, 0.5).acceleration == pytest.approx(2.0)  # 5 m/s
    assert action.target_speed_command(base, -1.0, 9.0, 10.0, 20.0, 0.5).acceleration == -6.0  # stand: full brake
    assert action.target_speed_command(base, 1.0, 10.0, 30.0, 20.0, 1.0).acceleration == pytest.approx(3.0)  # capped
    assert action.target_speed_command(base, 1.0, 20.0, float("inf"), 20.0, 1.0).acceleration == 0.0  # no limit
    # through the env: +1 holds the limit, and the comfort term reads the acceleration commanded, not the target
    env = DrivingEnv(backend=FakeBackend(start_speed=SPEED_LIMIT, leader_gap=None), throttle_mode="target")
    env.reset(seed=0)
    for throttle in (1.0, 1.0, 0.0):
        _, _, _, _, info = env.step(np.array([throttle, 0.0], dtype=np.float32))
    assert info["speed"] == pytest.approx(SPEED_LIMIT - 6.0 * 0.5)  # halving the target brakes at the limit
    assert info["rewards"]["comfort"] == pytest.approx(comfort_reward(1.0, 0.0))  # throttle 0 -> -1: rate 1
    assert info["action"][0] == 0.0
    with pytest.raises(ConfigError, match="throttle_mode must be one of"):
        EnvConfig(scenario="tiny", throttle_mode="speed")


def test_the_look_ahead_limit_brakes_to_the_next_lanes_limit_by_the_lanes_end():
    assert action.limit_speed(13.9, 7.2, 200.0, 2.0) == 13.9  # far from the end: the lane's limit
    # 20 m + 2 m from the end: v^2 = 7.2^2 + 2 * 2 * 20
    assert action.limit_speed(13.9, 7.2, 22.0, 2.0) == pytest.approx(math.sqrt(7.2**2 + 80.0))
    assert action.limit_speed(13.9, 7.2, 1.0, 2.0) == pytest.approx(7.2)  # at the end: the next limit
    assert action.limit_speed(8.3, 13.9, 5.0, 2.0) == 8.3  # a faster next lane: the lane's own limit
    assert action.limit_speed(8.3, 0.0, 5.0, 2.0) == 8.3  # no next lane known
    assert action.limit_speed(8.3, 7.2, math.inf, 2.0) == 8.3
    with pytest.raises(ConfigError, match="throttle_mode must be one of"):
        EnvConfig(scenario="tiny", throttle_mode="target_ahead")


def test_a_capped_acceleration_is_the_policys_below_the_look_ahead_speed_and_capped_at_it():
    from fakes import SPEED_LIMIT

    from sumo_env.reward import comfort_reward

    env = DrivingEnv(backend=FakeBackend(start_speed=SPEED_LIMIT - 1.0, leader_gap=None), throttle_mode="acceleration-capped")
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([0.2, 0.0], dtype=np.float32))  # 0.6 m/s^2 for 0.5 s: under the cap
    assert info["speed"] == pytest.approx(SPEED_LIMIT - 0.7)
    _, _, _, _, info = env.step(np.array([1.0, 0.0], dtype=np.float32))  # 3 m/s^2 would pass the limit: 1.4 reach it
    assert info["speed"] == pytest.approx(SPEED_LIMIT)
    assert info["rewards"]["comfort"] == pytest.approx(comfort_reward(1.4 / 3.0 - 0.2, 0.0))  # the throttle commanded
    _, _, _, _, info = env.step(np.array([1.0, 0.0], dtype=np.float32))  # at the limit, +1 holds it
    assert info["speed"] == pytest.approx(SPEED_LIMIT)
    _, _, _, _, info = env.step(np.array([-0.5, 0.0], dtype=np.float32))  # braking is the policy's own
    assert info["speed"] == pytest.approx(SPEED_LIMIT - 1.5)


def test_a_longer_target_speed_time_tracks_the_target_more_gently():
    from fakes import SPEED_LIMIT

    base = action.to_command(np.array([0.0, 0.0]))
    # from 8 m/s to a 9 m/s target: 1 m/s in 0.5 s by default, in 2 s with a 2 s time constant
    assert action.target_speed_command(base, 0.8, 8.0, 10.0, 20.0, 0.5).acceleration == pytest.approx(2.0)
    assert action.target_speed_command(base, 0.8, 8.0, 10.0, 20.0, 0.5, 2.0).acceleration == pytest.approx(0.5)
    # a far target still gets the full acceleration and the full brake
    assert action.target_speed_command(base, 1.0, 0.0, 10.0, 20.0, 0.5, 2.0).acceleration == pytest.approx(3.0)
    assert action.target_speed_command(base, -1.0, 13.0, 10.0, 20.0, 0.5, 2.0).acceleration == pytest.approx(-6.0)
    # through the env: the same target, half the step's acceleration at twice the time constant
    speeds = {}
    for tracking in (0.5, 1.0):
        env = DrivingEnv(
            backend=FakeBackend(start_speed=SPEED_LIMIT, leader_gap=None), throttle_mode="target", target_speed_time=tracking
        )
        env.reset(seed=0)
        _, _, _, _, info = env.step(np.array([0.8, 0.0], dtype=np.float32))  # the target: 0.9 x the limit
        speeds[tracking] = info["speed"]
    assert SPEED_LIMIT - speeds[1.0] == pytest.approx(0.5 * (SPEED_LIMIT - speeds[0.5]))
    for bad in (0.0, -1.0, 11.0):
        with pytest.raises(ConfigError, match=r"target_speed_time must be in \(0, 10\]"):
            EnvConfig(scenario="tiny", throttle_mode="target", target_speed_time=bad)


def test_default_observation_scales_are_150_m_and_20_m_per_s():
    config = EnvConfig(neighbours=1, scenario="tiny")
    assert (config.position_scale, config.speed_scale, config.neighbours, config.sensing_radius) == (150.0, 20.0, 1, 60.0)
    ego = EgoState(
        x=0.0,
        y=0.0,
        speed=10.0,
        heading=0.0,
        acceleration=0.0,
        lane_offset=0.0,
        lane_width=3.5,
        lane_heading_difference=0.0,
        route_lane_offset=0.0,
        speed_limit=10.0,
    )
    ahead = (75.0, 0.0, 0.0, 0.0, 0.0, 0.0, 75.0, 0.0)  # 75 m ahead, standing
    obs = observe(Frame(time=0.0, ego=ego, neighbours=(ahead,)), config, (0.0, 0.0))
    assert obs[1, 1] == pytest.approx(0.5) and obs[1, 3] == pytest.approx(-0.5)  # 75/150, (0 - 10)/20


def test_an_arrival_in_a_colliding_frame_is_no_success():
    ego = EgoState(
        x=0.0,
        y=0.0,
        speed=5.0,
        heading=0.0,
        acceleration=0.0,
        lane_offset=0.0,
        lane_width=3.5,
        lane_heading_difference=0.0,
        route_lane_offset=0.0,
        speed_limit=10.0,
    )
    info = step_info(Frame(time=1.0, ego=ego, collided=True, arrived=True), None, None)
    assert info["is_success"] is False


def test_sumo_is_started_with_the_reset_seed_never_the_clock():
    env = gym.make(sumo_env.ENV_ID, scenario="tiny")
    try:
        backend = env.unwrapped.backend
        args = backend._sumo_args(1234)
        assert args[args.index("--seed") + 1] == "1234" and "--random" not in args
        _, info = env.reset(seed=77)
        assert info["simulator_seed"] == 77
    finally:
        env.close()


def _episode(backend, scenario, seed, steps=25):
    env = gym.make(sumo_env.ENV_ID, backend=backend, scenario=scenario)
    rng = np.random.default_rng(0)
    try:
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for _ in range(steps):
            obs, reward, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 2).astype(np.float32))
            out.append(obs)
            if terminated or truncated:
                break
    finally:
        env.close()
    return np.array(out)


@pytest.mark.parametrize("backend, scenario", [("sumo", "tiny"), ("highway", "roundabout")])
def test_the_same_seed_replays_the_same_episode_seconds_apart(backend, scenario):
    """A simulator seeded from the clock (SUMO's --random, changing once a second) would make these differ."""
    first = _episode(backend, scenario, seed=31)
    time.sleep(1.2)
    second = _episode(backend, scenario, seed=31)
    np.testing.assert_array_equal(first, second)


def test_training_twice_seconds_apart_gives_the_same_model(tmp_path):
    import torch
    from stable_baselines3 import PPO

    from agents import train

    runs = []
    for k in range(2):
        out = tmp_path / f"r{k}"
        assert (
            train.main(
                ["--scenario", "tiny", "--total-timesteps", "256", "--out", str(out), "--no-progress", "--checkpoint-freq", "0"]
            )
            == 0
        )
        runs.append(PPO.load(out / "model.zip", device="cpu").policy.state_dict())
        time.sleep(1.2)
    for key, value in runs[0].items():
        assert torch.equal(value, runs[1][key]), key


def test_sumo_neighbours_are_sorted_nearest_first_whatever_order_sumo_hands_them():
    from sumo_env.backends.sumo.backend import (
        EGO,
        VAR_ANGLE,
        VAR_LANEPOSITION_LAT,
        VAR_POSITION,
        VAR_SPEED,
        VAR_SPEED_LAT,
        SumoBackend,
    )

    def car(x, y):
        return {VAR_POSITION: (x, y), VAR_SPEED: 5.0, VAR_ANGLE: 90.0, VAR_SPEED_LAT: 0.0, VAR_LANEPOSITION_LAT: 0.0}

    context = {"far": car(50.0, 0.0), "ego": car(0.0, 0.0), "near": car(5.0, 0.0), "middle": car(0.0, -20.0)}
    rows = SumoBackend._neighbours(None, context, 0.0, 0.0, EGO)
    assert [round(r[6]) for r in rows] == [5, 20, 50]
    assert math.isclose(rows[0][7], 0.0, abs_tol=1e-9)  # SUMO's angle 90 (east) is heading 0
