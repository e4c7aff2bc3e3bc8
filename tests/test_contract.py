"""One contract over both backends: same spaces, info keys, API checks, determinism, errors."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import sumo_env
from sumo_env.backends import get as backend_spec
from sumo_env.controllers import LaneFollower, make_controller
from sumo_env.errors import ConfigError, ScenarioError

BACKENDS = ["sumo", "highway"]


@pytest.fixture(params=BACKENDS)
def env(request):
    env = gym.make(sumo_env.ENV_ID, backend=request.param, scenario="roundabout")
    yield env
    env.close()


def _episode(env, seed, steps=40):
    policy = LaneFollower(env.unwrapped.config)
    obs, info = env.reset(seed=seed)
    out, infos = [obs], [info]
    for _ in range(steps):
        action, _ = policy.predict(obs)
        obs, reward, terminated, truncated, info = env.step(action)
        out.append(np.append(obs.ravel(), reward))
        infos.append(info)
        if terminated or truncated:
            break
    return out, infos


def test_spaces_are_identical_across_backends():
    spaces = []
    for backend in BACKENDS:
        env = gym.make(sumo_env.ENV_ID, backend=backend, scenario="roundabout")
        spaces.append((env.observation_space, env.action_space))
        env.close()
    assert spaces[0] == spaces[1]


def test_check_env(env):
    gym_check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(env.unwrapped, warn=True)


def test_info_keys_are_the_same_on_both_backends():
    keys = []
    for backend in BACKENDS:
        env = gym.make(sumo_env.ENV_ID, backend=backend, scenario="roundabout")
        _, infos = _episode(env, seed=1, steps=3)
        env.close()
        keys.append((set(infos[0]), set(infos[-1]), set(infos[-1]["rewards"])))
    assert keys[0] == keys[1]


def test_same_seed_same_episode_different_seed_differs(env):
    first, _ = _episode(env, seed=21)
    again, _ = _episode(env, seed=21)
    other, _ = _episode(env, seed=22)
    assert len(first) == len(again)
    for a, b in zip(first, again, strict=True):
        np.testing.assert_array_equal(a, b)
    assert len(first) != len(other) or any(not np.array_equal(a, b) for a, b in zip(first, other, strict=False))


def test_lane_follower_drives_and_reports_progress(env):
    _, infos = _episode(env, seed=3, steps=30)
    assert infos[-1]["progress"] > 30.0 and not infos[-1]["collided"]
    # within the lane (highway-env's entry lanes meet its ring up to ~1.5 m off the ring lane's centre)
    assert all(abs(i["lane_offset"]) < i["lane_width"] / 2 for i in infos[1:])


def test_unknown_scenario_on_highway_names_the_backend():
    with pytest.raises(
        ScenarioError,
        match=r"not available on backend .highway.: its scenario.toml has no \[highway\] table"
        r".*highway-v0, merge-v0, onramp, roundabout, roundabout2",
    ):
        gym.make(sumo_env.ENV_ID, backend="highway", scenario="tiny")


@pytest.mark.parametrize(
    "backend, option, match",
    [
        ("highway", {"sumo_interface": "traci"}, "sumo_interface='traci' is only supported by backend 'sumo'"),
        ("highway", {"sumo_gui": True}, "only supported by backend 'sumo'"),
        ("sumo", {"steering_mode": "angle"}, "steering_mode='angle' is only supported by backend 'highway'"),
    ],
)
def test_option_of_the_other_backend_is_refused(backend, option, match):
    with pytest.raises(ConfigError, match=match):
        gym.make(sumo_env.ENV_ID, backend=backend, scenario="roundabout", **option)


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_offset_steering_holds_a_small_bias_as_a_small_offset(backend):
    # in "lateral" mode a constant steering of 0.05 is a lateral speed, integrated into an offset of most of the
    # lane's half width; in "offset" mode it is a target 0.05 lane widths right of the centre
    offsets = {}
    for mode in ("lateral", "offset"):
        env = gym.make(sumo_env.ENV_ID, backend=backend, scenario="roundabout", steering_mode=mode)
        try:
            env.reset(seed=0)
            for _ in range(15):
                _, _, terminated, truncated, info = env.step(np.array([0.3, 0.05], dtype=np.float32))
                assert not (terminated or truncated)
            offsets[mode] = info["lane_offset"]
        finally:
            env.close()
    width = backend_spec(backend).lane_width
    assert offsets["offset"] == pytest.approx(-0.05 * width, abs=0.05)
    assert offsets["lateral"] < 2 * offsets["offset"]


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_a_target_speed_throttle_of_one_holds_the_lanes_limit(backend):
    env = gym.make(sumo_env.ENV_ID, backend=backend, scenario="roundabout", throttle_mode="target")
    try:
        env.reset(seed=0)
        for _ in range(8):
            _, _, terminated, truncated, info = env.step(np.array([1.0, 0.0], dtype=np.float32))
            assert not (terminated or truncated)
        assert info["speed"] == pytest.approx(env.unwrapped.last_frame.ego.speed_limit, abs=0.05)
        for _ in range(3):  # 0: half the limit
            _, _, _, _, info = env.step(np.array([0.0, 0.0], dtype=np.float32))
        assert info["speed"] == pytest.approx(0.5 * env.unwrapped.last_frame.ego.speed_limit, abs=0.05)
    finally:
        env.close()


def _drive(controller_name, seed, **options):
    env = gym.make(sumo_env.ENV_ID, scenario="tiny", observation="following", **options)
    try:
        controller = make_controller(controller_name, env)
        obs, _ = env.reset(seed=seed)
        rewards, done = [], False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(controller.predict(obs)[0])
            rewards.append(reward)
            done = terminated or truncated
        return rewards
    finally:
        env.close()


def test_scripted_drivers_send_offset_steering_and_capped_accelerations():
    # a learned driver's action modes: the clone's demonstrator drives the same episode in them
    for seed in (0, 1):
        plain = _drive("map-limit", seed)
        modes = _drive("map-limit", seed, steering_mode="offset", throttle_mode="acceleration-capped")
        assert len(modes) == len(plain) and modes == pytest.approx(plain, rel=1e-6)  # the cap's float round trip
    # off the lane's centre, the offset it sends is where its lateral speed takes it (any centering time)
    from sumo_env import action as action_map
    from sumo_env.config import EnvConfig
    from sumo_env.observation import observation_space

    lateral, offset = (
        LaneFollower(EnvConfig(scenario="tiny", steering_mode=mode), centering_time=2.0) for mode in ("lateral", "offset")
    )
    obs = np.zeros(observation_space(lateral.config).shape, np.float32)
    for distance in (-0.3, 0.05, 0.2):
        obs[0, 6] = distance
        lane_offset = distance * offset.lane_width
        expected = action_map.to_command(lateral.predict(obs)[0]).lateral_speed
        sent = action_map.offset_command(offset.predict(obs)[0], lane_offset, offset.lane_width).lateral_speed
        assert sent == pytest.approx(expected, abs=1e-6) and expected != 0.0
    for mode in ("target", "target-ahead"):  # a target speed is not an acceleration
        env = gym.make(sumo_env.ENV_ID, scenario="tiny", observation="following", throttle_mode=mode)
        try:
            with pytest.raises(ConfigError, match="send accelerations"):
                make_controller("map-limit", env)
        finally:
            env.close()


def test_highway_native_steering_angle_mode():
    env = gym.make(sumo_env.ENV_ID, backend="highway", scenario="roundabout", steering_mode="angle")
    try:
        env.reset(seed=0)
        _, _, _, _, info = env.step(np.array([0.0, 1.0], dtype=np.float32))  # full right wheel angle
        _, _, _, _, info = env.step(np.array([0.0, 1.0], dtype=np.float32))
        assert info["lane_offset"] < -0.5  # the car turned right off the lane centre
    finally:
        env.close()


@pytest.mark.parametrize("scenario", ["highway-v0", "merge-v0", "onramp", "roundabout2"])
def test_other_highway_scenarios_run(scenario):
    env = gym.make(sumo_env.ENV_ID, backend="highway", scenario=scenario)
    try:
        _, infos = _episode(env, seed=0, steps=10)
        assert infos[-1]["progress"] > 10.0 and infos[0]["route"]
    finally:
        env.close()


def test_demand_scale_changes_traffic_on_both_backends():
    for backend in BACKENDS:
        counts = []
        for scale in (0.0, 2.0):
            env = gym.make(sumo_env.ENV_ID, backend=backend, scenario="roundabout", demand_scale=scale, sensing_radius=500.0)
            obs, _ = env.reset(seed=5)
            counts.append(int(obs[1:, 0].sum()))
            env.close()
        assert counts[0] == 0 and counts[1] > 0, (backend, counts)


def test_fixed_route_on_highway_takes_the_entry_as_info_reports_it():
    env = gym.make(sumo_env.ENV_ID, backend="highway", scenario="roundabout")
    try:
        _, info = env.reset(seed=0, options={"route": ("ser-ses", "nxr")})
        assert info["entry"] == "ser-ses" and info["exit"] == "nxr"
        with pytest.raises(ScenarioError, match="unknown entry 'nowhere'"):
            env.reset(seed=0, options={"route": ("nowhere", "nxr")})
    finally:
        env.close()


def test_vehicle_count_counts_the_ego_and_the_traffic(env):
    """Both backends say how many vehicles they simulate (the benchmark reports it beside its rates)."""
    backend = env.unwrapped.backend
    assert backend.vehicle_count() == 0  # before the first reset
    env.reset(seed=4)
    assert backend.vehicle_count() >= 2  # the ego and the warmed-up traffic


def test_sumo_steps_bare_until_the_ego_leaves():
    """step_bare is SUMO's own cost without the env: it runs until the ego has left the road, then the episode is over."""
    from sumo_env.errors import UsageError

    env = gym.make(sumo_env.ENV_ID, scenario="roundabout")
    try:
        with pytest.raises(UsageError, match="before reset"):
            env.unwrapped.backend.step_bare(10)
        env.reset(seed=4)
        assert env.unwrapped.backend.step_bare(5) == 5
        done = env.unwrapped.backend.step_bare(100_000)
        assert 0 < done < 100_000  # the ego arrived (SUMO drove it on at its last speed) and the loop stopped
        with pytest.raises(UsageError, match="after the episode ended"):
            env.step(np.zeros(2, dtype=np.float32))
    finally:
        env.close()


def _worst_overshoot_at_full_throttle(backend: str, throttle_mode: str) -> float:
    """The most the ego runs over its lane's limit in 60 steps of throttle +1 from seed 3's start."""
    env = gym.make(sumo_env.ENV_ID, backend=backend, scenario="roundabout", throttle_mode=throttle_mode)
    try:
        env.reset(seed=3)
        worst = 0.0
        for _ in range(60):
            _, _, terminated, truncated, info = env.step(np.array([1.0, 0.0], dtype=np.float32))
            if terminated or truncated:
                break
            worst = max(worst, info["speed"] - info["speed_limit"])
        return worst
    finally:
        env.close()


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_a_target_ahead_throttle_of_one_slows_ahead_of_a_slower_lane(backend):
    """``target-ahead``'s +1 is the limit driver's pace: the ego never runs far over the limit of the lane it enters,
    where ``target``'s +1 (the current lane's limit) carries the approach speed into the junction."""
    overshoot = {mode: _worst_overshoot_at_full_throttle(backend, mode) for mode in ("target", "target-ahead")}
    assert overshoot["target-ahead"] < 1.5
    assert overshoot["target"] > overshoot["target-ahead"] + 1.0


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_a_capped_acceleration_of_one_never_runs_past_the_look_ahead_speed(backend):
    """``acceleration-capped``: full throttle, which in ``acceleration`` mode runs over every limit, drives as
    ``target-ahead``'s +1 does (the same look-ahead speed, reached within the acceleration limits)."""
    modes = ("acceleration", "acceleration-capped", "target-ahead")
    overshoot = {mode: _worst_overshoot_at_full_throttle(backend, mode) for mode in modes}
    assert overshoot["acceleration-capped"] == pytest.approx(overshoot["target-ahead"], abs=0.2)
    assert overshoot["acceleration"] > overshoot["acceleration-capped"] + 3.0
