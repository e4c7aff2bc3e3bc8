from pathlib import Path

import numpy as np
import pytest

from sumo_env.config import EnvConfig, RewardConfig, from_mapping, replace
from sumo_env.errors import ConfigError


def test_unknown_key_is_one_line_error_naming_it():
    with pytest.raises(ConfigError) as err:
        from_mapping(EnvConfig, {"neighbors": 4})
    message = str(err.value)
    assert "neighbors" in message and "known:" in message and "\n" not in message


def test_nested_reward_mapping_is_checked():
    config = from_mapping(EnvConfig, {"reward": {"ttc_floor": -2.0}})
    assert isinstance(config.reward, RewardConfig) and config.reward.ttc_floor == -2.0
    with pytest.raises(ConfigError, match="reward.ttc_flor"):
        from_mapping(EnvConfig, {"reward": {"ttc_flor": -2.0}})


@pytest.mark.parametrize(
    "options, match",
    [
        ({"backend": "carla"}, "unknown backend"),
        ({"coordinates": "polar"}, "coordinates"),
        ({"control_period": 0.25}, "multiple of step_length"),
        ({"neighbours": -1}, "neighbours"),
        ({"sumo_interface": "socket"}, "sumo_interface"),
        ({"sumo_gui": True}, "sumo_gui"),
        ({"max_speed": 0}, "max_speed"),
        ({"reward": {"ttc_threshold": 0}}, "ttc_threshold"),
    ],
)
def test_bad_values(options, match):
    with pytest.raises(ConfigError, match=match):
        from_mapping(EnvConfig, options)


def test_replace_checks_keys_and_substeps():
    config = replace(EnvConfig(), control_period=0.3)
    assert config.substeps == 3
    with pytest.raises(ConfigError, match="speed_limit"):
        replace(config, speed_limit=3)


_CONFIGS = sorted((Path(__file__).resolve().parent.parent / "agents" / "configs").glob("*.yml"))


@pytest.mark.parametrize("path", _CONFIGS, ids=[p.stem for p in _CONFIGS])
def test_every_shipped_config_resolves_for_its_algorithm(path):
    from agents import runconfig
    from sumo_env.scenarios import load_scenario

    content = runconfig.read_config_file(path)  # its base: chain resolved
    named = content.get("algo")  # a config that names its algorithm, else by its file name
    algo = named or ("ddpg" if "ddpg" in path.stem else "trpo" if "trpo" in path.stem else "ppo")
    backend = "highway" if "highway" in path.stem else "sumo"
    policy = (content.get("hyperparams") or {}).get("policy_kwargs") or {}
    init_from = "models/roundabout-sumo-trpo-scratch" if "init_from_log_std" in policy else None  # a fine-tune's
    tiled = {"egos": 8, "layout": "tiled"} if "tile_demand" in content else {}  # copies' demands need the copies
    config = runconfig.build(algo, backend, load_scenario("roundabout"), path, init_from=init_from, **tiled)
    runconfig.check_hyperparams(algo, config.hyperparams)


def test_a_new_backend_is_one_registry_entry_and_other_backends_options_are_refused_on_it():
    import gymnasium as gym

    import sumo_env
    from sumo_env import backends

    spec = backends.BackendSpec("fake", "a fake road", "fakes", "RegisteredFake", lane_width=3.5)
    backends.register(spec)
    try:
        env = gym.make(sumo_env.ENV_ID, backend="fake", scenario="tiny")
        obs, _ = env.reset(seed=0)
        assert env.observation_space.contains(obs)
        assert env.step(np.zeros(2, dtype=np.float32))[0].shape == obs.shape
        env.close()
        with pytest.raises(ConfigError, match="autopilot=True is only supported by backend 'sumo', not by backend 'fake'"):
            EnvConfig(backend="fake", autopilot=True)
        with pytest.raises(ConfigError, match="registered already"):
            backends.register(spec)
    finally:
        backends.REGISTRY.pop("fake")
    with pytest.raises(ConfigError, match="unknown backend 'fake'; known: sumo, highway"):
        EnvConfig(backend="fake")
