"""Run configuration: command-line arguments + hyperparameter YAML + an optional --config file.

Hyperparameters live in ``agents/hyperparams/<algo>.yml``, keyed by ``default`` and by
scenario name; training env options (the reward shaping) in ``agents/hyperparams/env.yml``. A ``--config`` file (YAML) may hold::

    algo: ppo                  # optional, must agree with --algo when both are given
    hyperparams: {learning_rate: 1.0e-4}
    env: {neighbours: 6, reward: {collision: -5.0}}
    pretrain: {controller: lane-follower, steps: 30000}   # behaviour-cloning warm start (agents.pretrain)

Unknown keys, unknown hyperparameters and unknown env options are one-line errors.
"""

from __future__ import annotations

import copy
import inspect
from pathlib import Path
from typing import Any

import yaml

from sumo_env.config import EnvConfig, RewardConfig, check_keys
from sumo_env.errors import ConfigError

HYPERPARAMS_DIR = Path(__file__).parent / "hyperparams"
ALGOS = ("ddpg", "ppo", "trpo")
CONFIG_FILE_KEYS = ("algo", "hyperparams", "env", "pretrain")
#: Keys of ours in the hyperparameter files, turned into SB3 objects by agents.train.
EXTRA_KEYS = ("action_noise_sigma",)
#: Env options a run config may not set: the run's own arguments decide them.
RUN_ENV_KEYS = ("backend", "scenario")


def algorithm_class(algo: str) -> type:
    if algo == "ppo":
        from stable_baselines3 import PPO

        from agents.vecenv import with_parallel_rollouts

        return with_parallel_rollouts(PPO)
    if algo == "ddpg":
        from stable_baselines3 import DDPG

        return DDPG
    if algo == "trpo":
        from sb3_contrib import TRPO

        from agents.vecenv import with_parallel_rollouts

        return with_parallel_rollouts(TRPO)
    raise ConfigError(f"unknown algorithm {algo!r}; known: {', '.join(ALGOS)}")


def read_yaml(path: str | Path, what: str) -> dict[str, Any]:
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except OSError as exc:
        raise ConfigError(f"{what} {path}: cannot be read ({exc.strerror})") from exc
    except yaml.YAMLError as exc:
        raise ConfigError(f"{what} {path}: not valid YAML: {' '.join(str(exc).split())}") from exc
    if not isinstance(data, dict):
        raise ConfigError(f"{what} {path}: expected a mapping at the top level")
    return data


def default_hyperparams(algo: str, scenario: str) -> dict[str, Any]:
    """The algorithm's defaults with the scenario's section (by scenario name) applied."""
    table = read_yaml(HYPERPARAMS_DIR / f"{algo}.yml", "hyperparameter file")
    params = copy.deepcopy(table.get("default", {}))
    params.update(copy.deepcopy(table.get(Path(scenario).name.removesuffix(".net.xml"), {})))
    return params


def default_env_options(scenario: str) -> dict[str, Any]:
    """Training env options from ``hyperparams/env.yml`` (default, then the scenario's section)."""
    table = read_yaml(HYPERPARAMS_DIR / "env.yml", "env options file")
    return merge(table.get("default", {}), table.get(Path(scenario).name.removesuffix(".net.xml"), {}))


def merge(base: dict[str, Any], override: dict[str, Any]) -> dict[str, Any]:
    """``base`` updated by ``override``; nested mappings (such as ``reward``) are merged key by key."""
    out = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def check_hyperparams(algo: str, params: dict[str, Any]) -> None:
    cls = algorithm_class(algo)
    accepted = set(inspect.signature(cls.__init__).parameters) - {"self", "env"}
    unknown = sorted(set(params) - accepted - set(EXTRA_KEYS))
    if unknown:
        raise ConfigError(f"unknown hyperparameter(s) {', '.join(unknown)} for {cls.__name__}")


def resolve(
    algo: str, scenario: str, config_file: str | Path | None
) -> tuple[str, dict[str, Any], dict[str, Any], dict[str, Any] | None]:
    """(algo, hyperparams, env options, pretrain options or None) for a run."""
    env_options: dict[str, Any] = {}
    overrides: dict[str, Any] = {}
    pretrain: dict[str, Any] | None = None
    if config_file is not None:
        data = read_yaml(config_file, "config file")
        unknown = sorted(set(data) - set(CONFIG_FILE_KEYS))
        if unknown:
            raise ConfigError(
                f"config file {config_file}: unknown key(s) {', '.join(unknown)}; known: {', '.join(CONFIG_FILE_KEYS)}"
            )
        if "algo" in data and data["algo"] != algo:
            raise ConfigError(f"config file {config_file} is for algo {data['algo']!r} but --algo is {algo!r}")
        overrides = dict(data.get("hyperparams") or {})
        env_options = dict(data.get("env") or {})
        if data.get("pretrain") is not None:
            from agents.pretrain import PretrainConfig

            pretrain = dict(data["pretrain"])
            PretrainConfig.from_mapping(pretrain)  # unknown keys: a one-line error now, not after the workers start
    if algo not in ALGOS:
        raise ConfigError(f"unknown algorithm {algo!r}; known: {', '.join(ALGOS)}")
    params = default_hyperparams(algo, scenario)
    params.update(overrides)
    check_hyperparams(algo, params)
    env_options = merge(default_env_options(scenario), env_options)
    fixed = sorted(set(env_options) & set(RUN_ENV_KEYS))
    if fixed:
        raise ConfigError(f"config file: env option(s) {', '.join(fixed)} are set by --backend/--scenario, not in 'env'")
    check_keys(EnvConfig, env_options, where="env")
    if isinstance(env_options.get("reward"), dict):
        check_keys(RewardConfig, env_options["reward"], where="env.reward")
    return algo, params, env_options, pretrain
