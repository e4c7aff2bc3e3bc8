"""The run configuration: a frozen :class:`RunConfig`, built, checked, written and read here only.

A run's configuration comes from the command line, the hyperparameter YAML of the
algorithm (``agents/hyperparams/<algo>.yml``, keyed by ``default`` and by scenario name),
the training env options (``agents/hyperparams/env.yml``, the reward shaping) and an
optional ``--config`` file (YAML)::

    algo: ppo                  # optional, must agree with --algo when both are given
    hyperparams: {learning_rate: 1.0e-4}
    env: {neighbours: 6, reward: {collision: -5.0}}
    pretrain: {controller: lane-follower, steps: 30000}   # imitation warm start (agents.pretrain)
    safety_layer: true         # the action inspector of agents.safety, in training and evaluation
    safety_penalty: 0.01       # training reward charged per action the layer replaced (agents.safety)
    objective: driving-score   # train on the driving score itself (agents.objective) instead of the env's reward
    lagrangian: {cost_limit: 0.01}   # constrained RL: a learned multiplier on the safety events (agents.lagrangian)

A config file may start from another one (``base: finetune-gap-anneal-floor``: a shipped config's name, or a path,
looked up beside the file first): its keys are merged over the base's, nested mappings key by key, and a key set to
``null`` removes the base's value (the default applies again); see :func:`read_config_file`.

Everything is checked for type and range before anything starts (unknown keys,
hyperparameters and env options, a string where a number goes, a negative step count):
a one-line :class:`~sumo_env.errors.ConfigError`. The run folder's ``config.yaml`` is the
resolved :class:`RunConfig`, read back by ``--resume``, ``evaluate`` and the tools.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import inspect
import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

import yaml

from agents import algorithms, seeds
from agents.atomic import write_text
from agents.lagrangian import LagrangianConfig
from sumo_env import backends
from sumo_env.config import EnvConfig, check_keys, check_types, from_mapping, privileged_options
from sumo_env.errors import ConfigError, SumoEnvError
from sumo_env.scenarios import Scenario, load_scenario

HYPERPARAMS_DIR = Path(__file__).parent / "hyperparams"
VEC_ENVS = ("hybrid", "subproc")
CONFIG_FILE_KEYS = (
    "base",
    "algo",
    "hyperparams",
    "env",
    "pretrain",
    "safety_layer",
    "safety_penalty",
    "objective",
    "lagrangian",
    "tile_demand",
)
#: Env options a run config may not set: the run's own arguments decide them.
RUN_ENV_KEYS = ("backend", "scenario")
MAX_ENVS = seeds.MAX_ENVS
MAX_TIMESTEPS = 10**10


def algorithm_class(algo: str) -> type:
    """The SB3 class of ``algo`` (:meth:`agents.algorithms.Algorithm.sb3_class`)."""
    return algorithms.get(algo).sb3_class()


def read_yaml(path: str | Path, what: str) -> dict[str, Any]:
    """A YAML mapping, or a one-line :class:`ConfigError` (unreadable, not YAML, not a mapping, binary)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise ConfigError(f"{what} {path}: cannot be read ({exc.strerror or exc})") from exc
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{what} {path}: not a text file") from exc
    except yaml.YAMLError as exc:
        raise ConfigError(f"{what} {path}: not valid YAML: {' '.join(str(exc).split())}") from exc
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"{what} {path}: expected a mapping at the top level, got {type(data).__name__}")
    return data


# ------------------------------------------------------------------ hyperparameters
_POSITIVE = ("learning_rate", "learning_rate_final", "clip_range", "clip_range_vf", "max_grad_norm", "cg_damping", "target_kl")
_NON_NEGATIVE = ("ent_coef", "vf_coef")
_UNIT_OPEN_CLOSED = ("gamma", "tau")  # (0, 1]
_UNIT = ("gae_lambda",)  # [0, 1]
_COUNTS = (
    "n_steps",
    "batch_size",
    "n_epochs",
    "buffer_size",
    "cg_max_steps",
    "line_search_max_iter",
    "n_critic_updates",
    "sub_sampling_factor",
    "stats_window_size",
    "train_freq",
    "target_update_interval",
)
_FLAGS = ("normalize_advantage", "use_sde", "optimize_memory_usage", "use_sde_at_warmup")


def check_hyperparams(algo: str, params: Mapping[str, Any]) -> None:
    """Unknown hyperparameters (not in the algorithm's constructor), and values of the wrong type or range."""
    algorithm = algorithms.get(algo)
    cls = algorithm.sb3_class()
    accepted = _accepted(cls)
    unknown = sorted(set(params) - accepted - set(algorithm.extra_keys) - set(algorithms.COMMON_KEYS))
    if unknown:
        raise ConfigError(f"unknown hyperparameter(s) {', '.join(unknown)} for {cls.__name__}")
    for name, value in params.items():
        _check_hyperparam(name, value)
    if algorithm.check is not None:
        algorithm.check(params)


@functools.cache
def _accepted(cls: type) -> frozenset[str]:
    return frozenset(inspect.signature(cls.__init__).parameters) - {"self", "env"}


def _number(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(f"hyperparams.{name} must be a finite number, got {value!r}")
    return float(value)


def _is_positive_number(text: str) -> bool:
    try:
        return math.isfinite(float(text)) and float(text) > 0
    except ValueError:
        return False


def _check_hyperparam(name: str, value: Any) -> None:  # noqa: C901 - one flat table of rules
    where = f"hyperparams.{name}"
    if name in _FLAGS and not isinstance(value, bool):
        raise ConfigError(f"{where} must be true or false, got {value!r}")
    if name in _COUNTS:
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ConfigError(f"{where} must be an integer >= 1, got {value!r}")
    elif name == "learning_starts":
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise ConfigError(f"{where} must be an integer >= 0, got {value!r}")
    elif name == "gradient_steps":
        if isinstance(value, bool) or not isinstance(value, int) or not (value >= 1 or value == -1):
            raise ConfigError(f"{where} must be an integer >= 1 (or -1: as many as env steps), got {value!r}")
    elif name in _POSITIVE:
        if value is None and name in ("clip_range_vf", "target_kl"):
            return
        if _number(name, value) <= 0:
            raise ConfigError(f"{where} must be > 0, got {value!r}")
    elif name == "ent_coef" and isinstance(value, str):  # SAC: "auto" or "auto_<initial value>", learned
        initial = value[len("auto_") :] if value.startswith("auto_") else None
        if value != "auto" and not (initial and _is_positive_number(initial)):
            raise ConfigError(f"{where} must be a number >= 0, 'auto' or 'auto_<initial value>' (SAC), got {value!r}")
    elif name == "action_noise_sigma":
        _check_action_noise_sigma(value)
    elif name in _NON_NEGATIVE:
        if _number(name, value) < 0:
            raise ConfigError(f"{where} must be >= 0, got {value!r}")
    elif name in _UNIT_OPEN_CLOSED:
        if not 0 < _number(name, value) <= 1:
            raise ConfigError(f"{where} must be in (0, 1], got {value!r}")
    elif name in _UNIT:
        if not 0 <= _number(name, value) <= 1:
            raise ConfigError(f"{where} must be in [0, 1], got {value!r}")
    elif name == "policy":
        if value not in ("MlpPolicy",):
            raise ConfigError(f"{where} must be 'MlpPolicy' (the observation is a flat Box), got {value!r}")
    elif name == "policy_kwargs":
        _check_policy_kwargs(value)


def _check_policy_kwargs(value: Any) -> None:
    if not isinstance(value, Mapping):
        raise ConfigError(f"hyperparams.policy_kwargs must be a mapping, got {value!r}")
    _check_log_std_init(value.get("log_std_init"))
    _check_action_mean_init(value.get("action_mean_init"))
    if value.get("init_from_log_std") is not None:
        where = "hyperparams.policy_kwargs.init_from_log_std"
        _check_per_action(where, value["init_from_log_std"], -20.0, 2.0, "[-20, 2] (a log std)")
    if not isinstance(value.get("split_actions", False), bool):
        raise ConfigError(f"hyperparams.policy_kwargs.split_actions must be true or false, got {value['split_actions']!r}")
    extractor = value.get("features_extractor", "flatten")
    if extractor not in EXTRACTORS:
        raise ConfigError(f"hyperparams.policy_kwargs.features_extractor must be one of {EXTRACTORS}, got {extractor!r}")
    arch = value.get("net_arch")
    if arch is None:
        return
    layers = list(arch.values()) if isinstance(arch, Mapping) else [arch]
    for layer in layers:
        if not isinstance(layer, list) or not all(isinstance(n, int) and not isinstance(n, bool) and n >= 1 for n in layer):
            raise ConfigError(f"hyperparams.policy_kwargs.net_arch must be a list of layer sizes (integers >= 1), got {arch!r}")
        weights = sum(a * b for a, b in zip(layer, layer[1:], strict=False)) + (layer[0] * 128 if layer else 0)
        if len(layer) > MAX_LAYERS or max(layer, default=0) > MAX_LAYER_SIZE or weights > MAX_WEIGHTS:
            raise ConfigError(
                f"hyperparams.policy_kwargs.net_arch {arch!r} is too large: at most {MAX_LAYERS} layers of at most "
                f"{MAX_LAYER_SIZE} units and {MAX_WEIGHTS:,} weights a network (the observation is ~70 numbers)"
            )


#: Names of ``policy_kwargs.features_extractor`` (the project's key): "flatten" is SB3's default (the flattened
#: observation), "social-attention" :class:`agents.extractors.SocialAttention`.
EXTRACTORS = ("flatten", "social-attention")

#: The action's dimensions (throttle, steering), the order of a per-action ``log_std_init``.
ACTION_DIMS = ("throttle", "steering")


def _check_log_std_init(value: Any) -> None:
    """``log_std_init``: a number (SB3's), or one per action dimension (throttle, steering): PPO/TRPO's Gaussian
    starts with that exploration std per dimension (e.g. a narrow steering where leaving the road ends an episode)."""
    if value is not None:
        _check_per_action("hyperparams.policy_kwargs.log_std_init", value, -20.0, 2.0, "[-20, 2] (a log std)")


def _check_action_noise_sigma(value: Any) -> None:
    """``action_noise_sigma`` (DDPG/TD3, the project's key): the exploration noise's std, one number for every action
    dimension or one per dimension (throttle, steering), as PPO/TRPO's per-action ``log_std_init``."""
    _check_per_action("hyperparams.action_noise_sigma", value, 0.0, 2.0, "[0, 2] (a std, in action units)")


def _check_per_action(where: str, value: Any, low: float, high: float, bounds: str) -> None:
    """A number in [``low``, ``high``] for every action dimension, or a list of one per dimension (:data:`ACTION_DIMS`);
    ``bounds`` says the range and its unit in the one-line error."""
    values = value if isinstance(value, list) else [value]
    if isinstance(value, list) and len(value) != len(ACTION_DIMS):
        raise ConfigError(f"{where} must be a number or a list of {len(ACTION_DIMS)} ({', '.join(ACTION_DIMS)}), got {value!r}")
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not low <= float(v) <= high:
            raise ConfigError(f"{where} must be a number in {bounds} or a list of such, got {value!r}")


def _check_action_mean_init(value: Any) -> None:
    """``action_mean_init`` (the project's key, not SB3's): one action per dimension (throttle, steering) where the
    Gaussian's mean starts (the action layer's bias; its weights start near 0). A zero-mean throttle brakes on
    average (braking is twice as strong as accelerating), so an untrained policy comes to a stop."""
    if value is None:
        return
    where = "hyperparams.policy_kwargs.action_mean_init"
    if not isinstance(value, list) or len(value) != len(ACTION_DIMS):
        raise ConfigError(f"{where} must be a list of {len(ACTION_DIMS)} ({', '.join(ACTION_DIMS)}), got {value!r}")
    for v in value:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not -1.0 <= float(v) <= 1.0:
            raise ConfigError(f"{where} must be actions in [-1, 1], got {value!r}")


#: Bounds on a network's size (``net_arch``): a [100000, 100000] tried to allocate 40 GB. 16 x 4096 would still be
#: far beyond what the task needs; the weight bound (~64 MB of float32) is what protects the machine.
MAX_LAYERS = 16
MAX_LAYER_SIZE = 4096
MAX_WEIGHTS = 16_000_000


def default_hyperparams(algo: str, scenario: str) -> dict[str, Any]:
    """The algorithm's defaults with the scenario's section (by scenario name) applied."""
    path = HYPERPARAMS_DIR / f"{algo}.yml"
    table = read_yaml(path, "hyperparameter file") if path.is_file() else {}  # none: SB3's defaults
    params = copy.deepcopy(table.get("default", {}))
    params.update(copy.deepcopy(table.get(scenario, {})))
    return params


def default_env_options(scenario: str) -> dict[str, Any]:
    """Training env options from ``hyperparams/env.yml`` (default, then the scenario's section by name)."""
    table = read_yaml(HYPERPARAMS_DIR / "env.yml", "env options file")
    return merge(table.get("default", {}), table.get(scenario, {}))


def merge(base: Mapping[str, Any], override: Mapping[str, Any], *, null_drops: bool = False) -> dict[str, Any]:
    """``base`` updated by ``override``; nested mappings (such as ``reward``) are merged key by key. With
    ``null_drops`` (a config file over its ``base:``), a key set to ``None`` removes the base's value instead, so
    that the default applies again, at any depth."""
    out = copy.deepcopy(dict(base))
    for key, value in override.items():
        if value is None and null_drops:
            out.pop(key, None)
        elif isinstance(value, Mapping) and (null_drops or isinstance(out.get(key), Mapping)):
            below = out.get(key)
            out[key] = merge(below if isinstance(below, Mapping) else {}, value, null_drops=null_drops)
        else:
            out[key] = copy.deepcopy(value)
    return out


# ------------------------------------------------------------------ the warm start
@dataclass(frozen=True)
class PretrainConfig:
    """The imitation warm start (:mod:`agents.pretrain`): behaviour cloning, then DAgger rounds."""

    controller: str = "lane-follower"
    """The demonstrator (a scripted controller of :mod:`sumo_env.controllers`)."""
    steps: int = 30_000
    """Env steps of demonstrations per round."""
    epochs: int = 30
    """Passes over all the data gathered so far, per round."""
    batch_size: int = 256
    learning_rate: float = 1.0e-3
    log_std: float = -1.5
    """PPO/TRPO: the exploration std after cloning is exp(log_std)."""
    steering_log_std: float | None = None
    """PPO/TRPO: the steering's log std after cloning, where it differs from the throttle's ``log_std`` (None: the
    same); e.g. a narrow steering for a target-offset steering the demonstrator holds at the lane's centre."""
    dagger_rounds: int = 3
    """Rounds after the first in which the clone drives and the demonstrator labels (DAgger)."""
    anchor_steps: int = 0
    """During RL: gradient steps of behaviour cloning on the demonstrations after every rollout (0: none), which
    keeps the policy near the demonstrator where the RL signal is too weak to say anything (e.g. the steering)."""
    anchor_weight: float = 1.0
    """The anchor's learning rate as a multiple of the RL learning rate."""
    anchor_decay: float = 1.0
    """The anchor's weight is multiplied by this after every rollout (DAPG's decaying cloning term: 0.95, after
    Rajeswaran et al., 2018); 1 keeps it fixed."""
    steering_anchor_decay: float | None = None
    """The steering's anchor decay, where it differs from the throttle's ``anchor_decay`` (None: the same); e.g. 1
    keeps the steering anchored to a demonstrator that holds the lane's centre while the throttle's anchor fades."""
    actor_frozen_rollouts: int = 0
    """PPO/TRPO: RL rollouts after the warm start in which only the critic learns (the actor's parameters are put
    back after each update; PIRLNav's critic warm-up, Ramrakhya et al., 2023), so that the first policy updates are
    made with a critic fitted to the RL return rather than to the demonstrator's."""

    def __post_init__(self) -> None:
        check_types(self, "pretrain")
        if self.anchor_steps < 0 or not self.anchor_weight >= 0:
            raise ConfigError(
                f"pretrain.anchor_steps and anchor_weight must be >= 0, got {self.anchor_steps}, {self.anchor_weight}"
            )
        for name in ("anchor_decay", "steering_anchor_decay"):
            value = getattr(self, name)
            if value is not None and not 0 < value <= 1:
                raise ConfigError(f"pretrain.{name} must be in (0, 1], got {value}")
        if self.steering_anchor_decay is not None and self.anchor_steps == 0:
            raise ConfigError("pretrain.steering_anchor_decay needs the anchor: set pretrain.anchor_steps > 0")
        if self.actor_frozen_rollouts < 0:
            raise ConfigError(f"pretrain.actor_frozen_rollouts must be >= 0, got {self.actor_frozen_rollouts}")
        if min(self.steps, self.epochs, self.batch_size) < 1 or self.dagger_rounds < 0:
            raise ConfigError(
                f"pretrain: steps, epochs, batch_size must be >= 1 and dagger_rounds >= 0, got "
                f"{self.steps}, {self.epochs}, {self.batch_size}, {self.dagger_rounds}"
            )
        if self.dagger_rounds >= seeds.MAX_DEMO_ROUNDS:
            raise ConfigError(f"pretrain.dagger_rounds must be < {seeds.MAX_DEMO_ROUNDS}, got {self.dagger_rounds}")
        if not self.learning_rate > 0:
            raise ConfigError(f"pretrain.learning_rate must be > 0, got {self.learning_rate}")
        for name in ("log_std", "steering_log_std"):
            value = getattr(self, name)
            if value is not None and not -20.0 <= value <= 2.0:
                raise ConfigError(f"pretrain.{name} must be in [-20, 2] (a log std), got {value}")
        from sumo_env.controllers import CONTROLLERS

        if self.controller not in CONTROLLERS:
            raise ConfigError(f"pretrain.controller {self.controller!r} is not one of {', '.join(CONTROLLERS)}")


# ------------------------------------------------------------------ the run
@dataclass(frozen=True)
class RunConfig:
    """Everything that defines a training run (its ``config.yaml``)."""

    algo: str
    backend: str
    scenario: str
    """The scenario as :func:`~sumo_env.scenarios.load_scenario` resolves it again (a shipped name or an absolute path)."""
    seed: int = 0
    total_timesteps: int = 100_000
    n_envs: int = 1
    vec_env: str = "hybrid"
    layout: str = "shared"
    """With ``egos`` > 1, where the slots drive (:data:`sumo_env.multi.LAYOUTS`): "shared" (among the human drivers of
    one network) or "tiled" (each in its own copy of the network, with the scenario's demand)."""
    tile_demand: tuple[float, ...] = ()
    """With ``layout`` "tiled": copy ``k``'s human demand is also multiplied by ``tile_demand[k % len]`` (training
    in a spread of densities; :class:`sumo_env.multi.MultiEgoSim`); empty: every copy at ``env.demand_scale``.
    Training only: evaluation drives the single-ego env at ``env.demand_scale``."""
    egos: int = 1
    """Automated vehicles per simulation, each a training env of its own (:mod:`agents.slots`; 1: the single-ego
    env). The recipe's ``n_steps`` is then the simulation's rollout, ``n_steps / egos`` per slot, so a recipe
    updates as often at any ``egos``; with ``n_envs`` > 1, each env is a simulation of ``egos`` slots, in a process
    of its own (:class:`agents.slots.SlotShards`)."""
    checkpoint_freq: int = 20_000
    """Env steps between checkpoints (0: none)."""
    eval_freq: int = 0
    """Env steps between evaluations on validation episodes, the best model kept in ``best/`` (0: none)."""
    eval_episodes: int = 30
    """Validation episodes of each of those evaluations."""
    hyperparams: dict[str, Any] = field(default_factory=dict)
    env: dict[str, Any] = field(default_factory=dict)
    """Env options of training and evaluation (EnvConfig fields but backend and scenario)."""
    pretrain: PretrainConfig | None = None
    safety_layer: bool = False
    """The action inspector of :mod:`agents.safety` is part of the policy (training and evaluation)."""
    safety_penalty: float = 0.0
    """Training reward subtracted for each action the safety layer replaced (>= 0; needs ``safety_layer``)."""
    objective: str = "env"
    """What training maximises: "env" (the env's reward: the paper's eq. 12 and its shaping) or "driving-score"
    (:mod:`agents.objective`)."""
    lagrangian: LagrangianConfig | None = None
    """Constrained RL: safety events cost a learned multiplier times their scale, within a budget
    (:mod:`agents.lagrangian`); None: no constraint."""
    privileged: bool = False
    """The run may set env options that let SUMO drive or protect the ego (:data:`sumo_env.config.PRIVILEGED_OPTIONS`;
    ``train --privileged``): its results are then privileged, and ``evaluate`` asks for ``--privileged`` too."""
    init_from: str | None = None
    """The model zip the run's policy started from (``train --init-from``: fine-tuning a trained model on this run's
    recipe), None: an untrained policy (or the imitation warm start of ``pretrain``)."""
    versions: dict[str, Any] = field(default_factory=dict)
    """Versions of the libraries the run was trained with."""

    def __post_init__(self) -> None:
        check_types(self)
        algorithm = algorithms.get(self.algo)
        backends.get(self.backend)
        seeds.check_run_seed(self.seed)
        if not 0 <= self.total_timesteps <= MAX_TIMESTEPS:
            raise ConfigError(f"--total-timesteps must be in [0, {MAX_TIMESTEPS:.0e}], got {self.total_timesteps}")
        if not 1 <= self.n_envs <= MAX_ENVS:
            raise ConfigError(f"--n-envs must be in [1, {MAX_ENVS}], got {self.n_envs}")
        from sumo_env.multi import LAYOUTS

        if self.layout not in LAYOUTS:
            raise ConfigError(f"--layout must be one of {', '.join(LAYOUTS)}, got {self.layout!r}")
        if self.egos != 1:
            self._check_egos()
        self._check_tile_demand()
        if self.vec_env not in VEC_ENVS:
            raise ConfigError(f"--vec-env must be one of {', '.join(VEC_ENVS)}, got {self.vec_env!r}")
        from agents.objective import OBJECTIVES

        if self.objective not in OBJECTIVES:
            raise ConfigError(f"objective must be one of {', '.join(OBJECTIVES)}, got {self.objective!r}")
        if self.checkpoint_freq < 0:
            raise ConfigError(f"--checkpoint-freq must be >= 0 (0: no checkpoints), got {self.checkpoint_freq}")
        if self.eval_freq < 0 or not 1 <= self.eval_episodes <= seeds.FAMILY_SIZE:
            raise ConfigError(
                f"--eval-freq must be >= 0 and --eval-episodes in [1, {seeds.FAMILY_SIZE:,}], got {self.eval_freq}, "
                f"{self.eval_episodes}"
            )
        if not 0.0 <= self.safety_penalty <= 100.0:
            raise ConfigError(f"safety_penalty must be in [0, 100], got {self.safety_penalty}")
        if self.safety_penalty and not self.safety_layer:
            raise ConfigError("safety_penalty charges the safety layer's interventions: it needs safety_layer: true")
        check_hyperparams(self.algo, self.hyperparams)
        self._check_policy_options(algorithm)
        if self.pretrain is not None:
            self._check_pretrain(algorithm)
        fixed = sorted(set(self.env) & set(RUN_ENV_KEYS))
        if fixed:
            raise ConfigError(f"env option(s) {', '.join(fixed)} are set by --backend/--scenario, not in 'env'")
        check_keys(EnvConfig, self.env, where="env")
        privileged = privileged_options(self.env)
        if privileged and not self.privileged:
            raise ConfigError(
                f"env option(s) {', '.join(privileged)} let SUMO drive or protect the ego: a privileged run; train it with "
                "--privileged (its results are then marked privileged)"
            )

    def _check_policy_options(self, algorithm: algorithms.Algorithm) -> None:
        """The project's ``policy_kwargs`` keys that need something of the run (their values: check_hyperparams)."""
        kwargs = self.hyperparams.get("policy_kwargs") or {}
        if kwargs.get("init_from_log_std") is not None and self.init_from is None:
            raise ConfigError(
                "hyperparams.policy_kwargs.init_from_log_std is the exploration a policy copied by --init-from goes on "
                "with: it needs --init-from"
            )
        if kwargs.get("split_actions") and not algorithm.on_policy:
            raise ConfigError(
                f"hyperparams.policy_kwargs.split_actions needs a Gaussian actor-critic (PPO, TRPO), not {self.algo.upper()}"
            )

    def _check_pretrain(self, algorithm: algorithms.Algorithm) -> None:
        if not algorithm.warm_start:
            raise ConfigError(
                f"--algo {self.algo} takes no imitation warm start (pretrain:): its policy is not one pretrain clones"
            )
        if self.init_from is not None:
            raise ConfigError("--init-from starts the policy from a trained model: it cannot be combined with pretrain:")
        if self.pretrain.actor_frozen_rollouts and not algorithm.on_policy:
            raise ConfigError(
                f"pretrain.actor_frozen_rollouts is for PPO/TRPO (an actor and a critic in one policy), not {self.algo}"
            )

    def _check_tile_demand(self) -> None:
        from sumo_env.multi import check_tile_demand

        if not self.tile_demand:
            return
        object.__setattr__(self, "tile_demand", check_tile_demand(self.tile_demand))
        if self.layout != "tiled" or self.egos < 2:
            raise ConfigError(
                f"tile_demand sets each tiled copy's demand: it needs --layout tiled and --egos > 1 "
                f"(got --layout {self.layout} --egos {self.egos})"
            )

    def _check_egos(self) -> None:
        from sumo_env.multi import check_egos

        check_egos(self.egos)
        refused = [
            (not backends.get(self.backend).slots, f"backend {self.backend!r} (one controlled vehicle per simulation)"),
            (
                not algorithms.get(self.algo).on_policy,
                f"--algo {self.algo} (an off-policy learner would store the idle slots' placeholder steps: use ppo or trpo)",
            ),
            (
                self.pretrain is not None and self.layout != "tiled",
                "a warm start on shared slots (its demonstrations come from the single-ego env, the task of tiled slots)",
            ),
        ]
        for bad, what in refused:
            if bad:
                raise ConfigError(f"--egos {self.egos} cannot be combined with {what}")
        _ = self.slot_steps

    @property
    def slot_steps(self) -> int:
        """Rollout steps per slot with ``egos``: the recipe's ``n_steps`` (SB3's default 2048 where it sets none) is
        the rollout of one simulation, shared by its slots."""
        n_steps = int(self.hyperparams.get("n_steps", 2048))
        if n_steps % self.egos:
            raise ConfigError(f"--egos {self.egos} must divide the rollout's n_steps {n_steps} (each slot collects a share)")
        return n_steps // self.egos

    @functools.cached_property
    def scenario_object(self) -> Scenario:
        """The run's :class:`~sumo_env.scenarios.Scenario` (loaded once)."""
        return load_scenario(self.scenario)

    def env_config(self, scenario: Scenario | None = None) -> EnvConfig:
        """The env configuration of the run (every option checked), on ``scenario`` (default: the run's)."""
        return from_mapping(EnvConfig, {**self.env, "backend": self.backend, "scenario": scenario or self.scenario_object})

    def updated(self, **changes: Any) -> RunConfig:
        """A copy with ``changes`` (checked again), keeping the resolved scenario."""
        new = dataclasses.replace(self, **changes)
        if "scenario_object" in self.__dict__ and "scenario" not in changes:
            new.__dict__["scenario_object"] = self.__dict__["scenario_object"]
        return new

    def to_dict(self) -> dict[str, Any]:
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        for key in ("pretrain", "lagrangian"):
            out[key] = asdict(getattr(self, key)) if getattr(self, key) is not None else None
            if out[key] is None:
                del out[key]
        if self.tile_demand:
            out["tile_demand"] = list(self.tile_demand)
        else:
            del out["tile_demand"]  # a run without it reads as every run made before it
        return out

    def write(self, run_dir: Path) -> None:
        write_text(run_dir / "config.yaml", yaml.safe_dump(self.to_dict(), sort_keys=False))
        write_text(run_dir / RUN_MARKER, "a run folder of agents.train: --force replaces only the files train wrote\n")


#: The file ``train`` writes into every run folder it makes: what tells a run from a folder that merely holds
#: files with the same common names (a user's own ``config.yaml``, an ``eval/`` folder).
RUN_MARKER = ".sumo-env-run"


def is_run_folder(run_dir: Path) -> bool:
    """Whether ``run_dir`` holds a run of ``train``: its marker, or (a run made before the marker) a ``config.yaml``
    that is a complete run config."""
    if (run_dir / RUN_MARKER).is_file():
        return True
    try:
        load(run_dir)
    except SumoEnvError:
        return False
    return True


#: The recipes shipped with the package (``--config teacher`` names ``agents/configs/teacher.yml``).
CONFIGS_DIR = Path(__file__).parent / "configs"


def shipped_configs() -> list[str]:
    """Names of the shipped run configs."""
    return sorted(p.stem for p in CONFIGS_DIR.glob("*.yml"))


def config_path(config_file: str | Path) -> Path:
    """A ``--config`` value as a file: a path that exists, else a shipped config by name (``teacher`` or
    ``teacher.yml``), so that the recipes work from a wheel install as they do from a checkout."""
    path = Path(config_file)
    if path.is_file():
        return path
    name = path.name.removesuffix(".yml").removesuffix(".yaml")
    shipped = CONFIGS_DIR / f"{name}.yml"
    if path.parent == Path(".") and shipped.is_file():
        return shipped
    import difflib

    names = shipped_configs()
    close = difflib.get_close_matches(name, names, n=3, cutoff=0.5)
    hint = f"closest: {', '.join(close)}; " if close else ""
    raise ConfigError(
        f"config file {config_file}: no such file, and no shipped config of that name; {hint}{len(names)} shipped "
        f"(the recipes: teacher, scratch-lagrangian-following; all: ls {CONFIGS_DIR})"
    )


#: How many ``base:`` files one config may stand on (a deeper chain is refused, as a loop is).
MAX_BASE_DEPTH = 16


def _base_path(base: Any, where: str, folder: Path | None) -> Path:
    if not isinstance(base, str) or not base.strip():
        raise ConfigError(f"config file {where}: 'base' must be a config's name or path, got {base!r}")
    if folder is not None:  # beside the file first: a recipe names its sibling, a user's file its neighbour
        for candidate in (folder / base, folder / f"{base}.yml"):
            if candidate.is_file():
                return candidate
    try:
        return config_path(base)
    except ConfigError as exc:
        raise ConfigError(f"config file {where}: base {base!r}: {exc}") from exc


def read_config_file(config_file: str | Path | Mapping[str, Any], _chain: tuple[Path, ...] = ()) -> dict[str, Any]:
    """A ``--config`` file (or its content as a mapping) with its ``base:`` chain resolved into one mapping.

    Each file's keys are checked against :data:`CONFIG_FILE_KEYS` where it is read (the error names that file); a
    chain that comes back to a file it has read, or runs deeper than :data:`MAX_BASE_DEPTH`, is a one-line
    :class:`ConfigError`."""
    if isinstance(config_file, Mapping):
        data, where, folder = dict(config_file), "(given)", None
    else:
        path = Path(config_file)
        data, where, folder = read_yaml(path, "config file"), str(path), path.parent
        _chain = (*_chain, path.resolve())
    unknown = sorted(str(k) for k in set(data) - set(CONFIG_FILE_KEYS))
    if unknown:
        raise ConfigError(f"config file {where}: unknown key(s) {', '.join(unknown)}; known: {', '.join(CONFIG_FILE_KEYS)}")
    for key in ("hyperparams", "env", "pretrain", "lagrangian"):
        if data.get(key) is not None and not isinstance(data[key], Mapping):
            raise ConfigError(f"config file {where}: '{key}' must be a mapping, got {data[key]!r}")
    if "base" not in data:
        return data
    base_path = _base_path(data.pop("base"), where, folder)
    if base_path.resolve() in _chain:
        raise ConfigError(f"config file {where}: base {base_path} is already in its own chain of bases (a loop)")
    if len(_chain) > MAX_BASE_DEPTH:
        raise ConfigError(f"config file {where}: more than {MAX_BASE_DEPTH} bases deep")
    return merge(read_config_file(base_path, _chain), data, null_drops=True)


def build(
    algo: str,
    backend: str,
    scenario: Scenario,
    config_file: str | Path | Mapping[str, Any] | None = None,
    **run: Any,
) -> RunConfig:
    """The resolved run configuration: defaults for ``scenario.name``, then ``config_file`` (a YAML path, or its
    content as a mapping), then ``run`` (the CLI's values)."""
    overrides: dict[str, Any] = {}
    env_options: dict[str, Any] = {}
    pretrain: PretrainConfig | None = None
    lagrangian: LagrangianConfig | None = None
    safety_layer = False
    safety_penalty = 0.0
    objective = "env"
    if config_file is not None and not isinstance(config_file, Mapping):
        config_file = config_path(config_file)
    if config_file is not None:
        data = read_config_file(config_file)
        if isinstance(config_file, Mapping):
            config_file = "(given)"
        if "algo" in data and data["algo"] != algo:
            raise ConfigError(f"config file {config_file} is for algo {data['algo']!r} but --algo is {algo!r}")
        overrides = dict(data.get("hyperparams") or {})
        env_options = dict(data.get("env") or {})
        if data.get("pretrain") is not None:
            pretrain = from_mapping(PretrainConfig, data["pretrain"], where="pretrain")
        if data.get("lagrangian") is not None:
            lagrangian = from_mapping(LagrangianConfig, data["lagrangian"], where="lagrangian")
        if "tile_demand" in data:
            run.setdefault("tile_demand", data["tile_demand"])
        safety_layer = data.get("safety_layer", False)
        safety_penalty = data.get("safety_penalty", 0.0)
        objective = data.get("objective", "env")
    algorithms.get(algo)
    hyperparams = {**default_hyperparams(algo, scenario.name), **overrides}
    env = merge(default_env_options(scenario.name), env_options)
    config = RunConfig(
        algo=algo,
        backend=backend,
        scenario=scenario.spec,
        hyperparams=hyperparams,
        env=env,
        pretrain=pretrain,
        safety_layer=safety_layer,
        safety_penalty=safety_penalty,
        objective=objective,
        lagrangian=lagrangian,
        **run,
    )
    config.__dict__["scenario_object"] = scenario  # the one resolved object, not loaded again
    config.env_config()  # every env option checked for type and range now, not in a worker
    return config


def load(run_dir: Path) -> RunConfig:
    """The :class:`RunConfig` of a run folder, or a one-line :class:`ConfigError`."""
    path = run_dir / "config.yaml"
    if not path.is_file():
        raise ConfigError(f"{run_dir}: no config.yaml there (not a run folder?)")
    data = read_yaml(path, "run config")
    try:
        return from_mapping(RunConfig, data, where="run config")
    except TypeError as exc:  # a required key missing
        raise ConfigError(f"{path}: not a complete run config ({exc})") from exc
    except SumoEnvError as exc:
        raise ConfigError(f"{path}: {exc}") from exc
