"""The env's fixed step() over the fake backend: no simulator involved."""

import numpy as np
import pytest
from fakes import FakeBackend

from sumo_env.errors import ActionError, ConfigError, UsageError

INFO_KEYS = {
    "rewards",
    "ttc",
    "lane_offset",
    "speed",
    "speed_limit",
    "acceleration",
    "vsp",
    "collided",
    "arrived",
    "time",
    "is_success",
}


def test_step_info_and_reward_terms(fake_env):
    env = fake_env()
    obs, info = env.reset(seed=3)
    assert env.observation_space.contains(obs)
    assert info["entry"] == "start"
    obs, reward, terminated, truncated, info = env.step(np.array([0.0, 0.0], dtype=np.float32))
    assert INFO_KEYS <= set(info)
    assert reward == pytest.approx(info["rewards"]["total"])
    assert info["rewards"]["comfort"] == 1.0  # first step: no change by definition
    assert not (terminated or truncated)


def test_comfort_uses_change_between_steps(fake_env):
    env = fake_env()
    env.reset(seed=0)
    env.step(np.array([0.5, 0.0]))
    _, _, _, _, info = env.step(np.array([-0.5, 0.5]))
    assert info["rewards"]["comfort"] == pytest.approx(1 - (1.0 + 0.5) / 4)


def test_collision_terminates_on_the_step_it_happens(fake_env):
    # 10 m/s, full throttle for 0.5 s covers 5.375 m: the 4 m gap closes in the first step
    env = fake_env(FakeBackend(leader_gap=4.0, leader_speed=0.0, start_speed=10.0))
    env.reset(seed=0)
    _, _, terminated, truncated, info = env.step(np.array([1.0, 0.0]))
    assert terminated and not truncated
    assert info["collided"] and not info["is_success"]
    assert info["rewards"]["ttc"] == env.config.reward.ttc_floor
    with pytest.raises(UsageError, match="reset"):
        env.step(np.array([0.0, 0.0]))


def test_arrival_is_success(fake_env):
    env = fake_env(FakeBackend(route_length=20.0, leader_gap=None))
    env.reset(seed=0)
    terminated = False
    while not terminated:
        _, reward, terminated, truncated, info = env.step(np.array([0.5, 0.0]))
        assert not truncated
    assert info["arrived"] and info["is_success"] and info["rewards"]["arrive"] == 1.0


def test_truncation_at_max_time(fake_env):
    env = fake_env(FakeBackend(route_length=1e6, leader_gap=None), max_episode_time=2.0)
    env.reset(seed=0)
    results = [env.step(np.array([0.0, 0.0]))[2:4] for _ in range(4)]
    assert results[-1] == (False, True) and all(r == (False, False) for r in results[:-1])


def test_the_time_out_price_is_paid_on_the_last_step_only(fake_env):
    env = fake_env(FakeBackend(route_length=1e6, leader_gap=None), max_episode_time=2.0, reward={"timeout": -100.0})
    env.reset(seed=0)
    steps = [env.step(np.array([0.0, 0.0])) for _ in range(4)]
    assert [s[4]["rewards"]["timeout"] for s in steps] == [0.0, 0.0, 0.0, 1.0]
    assert steps[-1][1] < -90.0 < min(s[1] for s in steps[:-1])


def test_nan_action_is_refused_and_loses_nothing(fake_env):
    backend = FakeBackend()
    env = fake_env(backend)
    env.reset(seed=0)
    with pytest.raises(ActionError, match="finite"):
        env.step(np.array([np.nan, 0.0], dtype=np.float32))
    assert backend.commands == []  # nothing reached the simulator
    env.step(np.array([0.0, 0.0]))  # and the episode goes on


def test_unknown_keyword_and_reset_option(fake_env):
    with pytest.raises(ConfigError, match="control_perod"):
        fake_env(control_perod=0.5)
    env = fake_env()
    with pytest.raises(ConfigError, match="reset option"):
        env.reset(options={"exit": "x"})


def test_seed_reaches_backend_and_fixes_rng(fake_env):
    a, b = fake_env(), fake_env()
    obs_a, _ = a.reset(seed=7)
    obs_b, _ = b.reset(seed=7)
    np.testing.assert_array_equal(obs_a, obs_b)
    assert a.backend.seeds == [7]
    obs_c, _ = b.reset(seed=8)
    assert not np.array_equal(obs_a, obs_c)


def test_steering_command_sign(fake_env):
    backend = FakeBackend(leader_gap=None)
    env = fake_env(backend)
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([0.0, 1.0]))  # +1 = to the right
    assert backend.commands[-1].lateral_speed < 0 and info["lane_offset"] < backend.noise
