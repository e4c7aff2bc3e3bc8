"""``evaluate``: test a trained model, a scripted baseline, or every baseline, on test seeds.

Runs ``--episodes`` test episodes (100 by default) on seeds disjoint from every training,
demonstration and validation seed (:mod:`agents.seeds`), then writes ``eval.json``
(every score and every episode) and ``eval.md`` (the table) and prints the table: the
headline first (success rate and the driving score of :mod:`agents.scores`), then the
paper's Table III (eq. 13 and the AHP-weighted total, exactly), then the rest.

* ``--baselines`` evaluates every scripted baseline (:data:`sumo_env.controllers.BASELINES`)
  on the same test seeds and prints them in one table (``compare``'s).
* ``--seeds 0 1 2`` evaluates on several test families (a run's own seed is its family);
  ``--families 5`` on five: the run's own family and the next four.
* ``--policy module:attribute`` evaluates any object with SB3's
  ``predict(obs, state=None, episode_start=None, deterministic=True) -> (action, state)``, or a
  callable that takes the env and returns one (a user's own driver), like any other row.
* A model whose run config lets SUMO drive or protect the ego (``sumo_safety``, ``autopilot``:
  :data:`sumo_env.config.PRIVILEGED_OPTIONS`) is refused unless ``--privileged`` is given; its
  result is then marked privileged, like the privileged baselines.
* ``--demand 0.5,1,1.5`` evaluates at several traffic levels on the same seeds and plots
  success and driving score against demand (``robustness.png``).

Examples::

    evaluate runs/roundabout-sumo-trpo-s0 --episodes 100
    evaluate runs/roundabout-sumo-trpo-s0 --backend highway
    evaluate --controller lane-follower --scenario roundabout
    evaluate --policy my_drivers:careful --scenario roundabout --families 5
    evaluate --baselines --scenario roundabout --episodes 100 --seeds 0 1 2
    evaluate runs/roundabout-sumo-trpo-s0 --demand 0.5,1,1.5

Ctrl-C writes the episodes finished so far (marked ``interrupted``) and exits 130.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np

from agents import algorithms, runconfig, safety, seeds
from agents.ahp import load_weights
from agents.atomic import model_data, saved_steps, write_text
from agents.envs import make_env
from agents.metrics import EpisodeRecorder, aggregate, markdown_table, records_as_dicts
from agents.runconfig import algorithm_class
from sumo_env.backends import BACKENDS
from sumo_env.cli import one_line, run_cli
from sumo_env.config import privileged_options
from sumo_env.controllers import BASELINES, CONTROLLERS, env_options_for, is_privileged, make_controller
from sumo_env.errors import ConfigError, EntryBlocked, UsageError
from sumo_env.scenarios import Scenario, load_scenario

#: demand_scale values ``--demand`` accepts.
MAX_DEMAND = 5.0
#: ``--families`` at most.
MAX_FAMILIES = 100


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="evaluate", description="Evaluate a model or baseline on test episodes.")
    p.add_argument("model", nargs="?", type=Path, help="run folder or model .zip")
    p.add_argument("--controller", choices=sorted(CONTROLLERS), help="evaluate a scripted controller instead of a model")
    p.add_argument("--baselines", action="store_true", help="evaluate every baseline: " + ", ".join(BASELINES))
    p.add_argument(
        "--policy",
        metavar="MODULE:ATTRIBUTE",
        help="evaluate your own driver: an object with predict(obs, state, episode_start, deterministic), or a "
        "callable that takes the env and returns one",
    )
    p.add_argument(
        "--privileged",
        action="store_true",
        help="allow a model whose run config lets SUMO drive or protect the ego (sumo_safety, autopilot); "
        "its result is marked privileged",
    )
    p.add_argument("--algo", choices=algorithms.names(), help="algorithm of a bare model .zip (read from config.yaml otherwise)")
    p.add_argument("--backend", choices=BACKENDS, help="default: the run's backend")
    p.add_argument("--scenario", help="default: the run's scenario")
    p.add_argument("--episodes", type=int, default=100, help="test episodes per family (default 100)")
    p.add_argument("--seed", type=int, help="test-seed family (default: the run's seed); never a training seed")
    p.add_argument("--seeds", type=int, nargs="+", help="several test-seed families, one evaluation each")
    p.add_argument(
        "--families", type=int, metavar="N", help="evaluate on N test families: the run's own (or --seed) and the next N-1"
    )
    p.add_argument("--split", choices=seeds.SPLITS, default="test", help="test episodes (default) or validation episodes")
    p.add_argument("--demand", help="comma-separated demand scales (e.g. 0.5,1,1.5): one evaluation each, same seeds")
    p.add_argument("--weights", type=Path, help="YAML/JSON: weights or an AHP pairwise-comparison matrix")
    p.add_argument("--stochastic", action="store_true", help="sample actions instead of the deterministic policy")
    p.add_argument("--safety-layer", choices=("on", "off"), help="the action inspector (agents.safety); default: as trained")
    p.add_argument("--out", type=Path, help="output folder (default: <run>/eval/<scenario>-<backend>)")
    p.add_argument("--video", type=int, default=0, metavar="N", help="record the first N test episodes as GIFs")
    p.add_argument("--plots", type=int, default=1, metavar="N", help="trajectory and time-series plots of the first N episodes")
    p.add_argument("--label", help="row label in compare tables (default: the algorithm or controller)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def model_location(path: Path) -> tuple[Path, Path]:
    """(model file, the run folder whose ``config.yaml`` describes it) of a run or model folder, a model zip, or a
    run's checkpoint (whose config is one folder up); neither is checked to exist."""
    if path.is_dir():
        return path / "model.zip", path
    return path, path.parent.parent if path.parent.name == "checkpoints" else path.parent


def _load_run(path: Path, algo: str | None) -> tuple[Path, dict[str, Any]]:
    """(model file, run config as a mapping) for a run folder or a model zip."""
    model_path, run_dir = model_location(path)
    if not model_path.is_file():
        raise ConfigError(f"no model at {model_path}")
    config: dict[str, Any] = runconfig.load(run_dir).to_dict() if (run_dir / "config.yaml").is_file() else {}
    if algo is not None:
        if config and config["algo"] != algo:
            raise ConfigError(f"--algo {algo} contradicts the run's algo {config['algo']} ({run_dir / 'config.yaml'})")
        config["algo"] = algo
    if "algo" not in config:
        raise ConfigError(f"{model_path}: no config.yaml beside it; say which algorithm with --algo")
    return model_path, config


def load_model(model_path: Path, algo: str, env: Any) -> Any:
    """An SB3 model, checked against ``env``'s spaces; a file that is no model is a one-line error."""
    import torch

    torch.set_num_threads(1)
    saved = saved_algo(model_path)
    if saved is not None and saved != algo:
        raise ConfigError(f"{model_path} holds a {saved.upper()} model, not {algo.upper()}: say --algo {saved}")
    try:
        model = algorithm_class(algo).load(model_path, device="cpu")
    except Exception as exc:  # noqa: BLE001 - SB3 raises anything from zipfile, pickle or torch on a bad file
        reason = f"{type(exc).__name__}: {one_line(exc, 200)}"
        raise ConfigError(f"{model_path}: not a readable {algo.upper()} model ({reason})") from exc
    check_spaces(model, env, model_path)
    return model


#: Run-config keys that do not change what is trained (which seed, where it is written, how fast it runs) or that
#: describe a run's target rather than a model (a checkpoint of a run is evaluated at its own steps: model_timesteps).
NOT_RECIPE = (
    "seed",
    "versions",
    "checkpoint_freq",
    "eval_freq",
    "eval_episodes",
    "n_envs",
    "vec_env",
    "total_timesteps",
    "egos",
    "layout",
)


#: Options added to a config section since 2026-12-22, with the default that trains what a run without them trained:
#: left out of the id while at that default, so that a run made before an option existed and one made after share
#: their id (a seed trained today pools with the same recipe's seeds of yesterday). Options added before then are
#: part of the ids already recorded (evaluations and model reports since), so they stay in.
ADDED_OPTIONS: dict[str, dict[str, Any]] = {
    "lagrangian": {
        "multiplier_kp": 0.0,
        "multiplier_kd": 0.0,
        "pid_ema": 0.95,
        "pid_delay": 10,
        "min_success": 0.0,
        "success_lr": 1.0,
        "max_success_multiplier": 3.0,
    },
    "pretrain": {"steering_log_std": None, "steering_anchor_decay": None},
}


def recipe_id(config: dict[str, Any]) -> str:
    """A short id of a run's recipe: its config without the seed and the bookkeeping (:data:`NOT_RECIPE`) and
    without later options at their defaults (:data:`ADDED_OPTIONS`), so that the seeds of one recipe share it and
    two recipes under one label do not."""
    import hashlib

    kept = {k: v for k, v in config.items() if k not in NOT_RECIPE}
    for section, defaults in ADDED_OPTIONS.items():
        if isinstance(kept.get(section), dict):
            kept[section] = {k: v for k, v in kept[section].items() if k not in defaults or v != defaults[k]}
    return hashlib.sha1(json.dumps(kept, sort_keys=True, default=str).encode()).hexdigest()[:8]


def _model_steps(model_path: Path) -> int | None:
    """The env steps a model zip was trained for (its own record), None when it does not say."""
    steps = saved_steps(model_path)
    return steps if steps >= 0 else None


def saved_algo(model_path: Path) -> str | None:
    """The algorithm an SB3 zip was saved by, read from its hyperparameters; None when the file does not say."""
    data = model_data(model_path)
    if data is None:
        return None  # not a readable model: loading it says so
    found = [a.name for a in algorithms.ALGORITHMS.values() if a.saved(data)]
    return found[0] if len(found) == 1 else None


def check_spaces(model: Any, env: Any, model_path: Path) -> None:
    """A clear error when the model was trained on other observation or action spaces than ``env`` has."""
    for kind in ("observation", "action"):
        expected, actual = getattr(model, f"{kind}_space"), getattr(env, f"{kind}_space")
        same = (
            expected.shape == actual.shape and np.allclose(expected.low, actual.low) and np.allclose(expected.high, actual.high)
        )
        if not same:
            raise ConfigError(
                f"model {model_path} was trained on {kind} space {expected} but this env has {actual}: "
                "evaluate with the env options it was trained with (e.g. neighbours)"
            )


def parse_demands(text: str | None) -> list[float | None]:
    """``"0.5,1,1.5"`` -> [0.5, 1.0, 1.5]; None -> [None] (the scenario's own demand)."""
    if text is None:
        return [None]
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ConfigError(f"--demand takes comma-separated numbers, got {text!r}") from None
    if not values or not all(0 <= v <= MAX_DEMAND for v in values):
        raise ConfigError(f"--demand values must be in [0, {MAX_DEMAND:g}], got {text!r}")
    if len(set(values)) != len(values):
        raise ConfigError(f"--demand names a value twice: {text!r}")
    return values


class Evaluation:
    """What to evaluate and where: one model or controller, its env, and the test seeds."""

    def __init__(self, args: argparse.Namespace, controller: str | None = None):
        self.args = args
        self.controller = controller if controller is not None else args.controller
        self.config: dict[str, Any] = {}
        self.policy_spec: str | None = None
        if args.model is not None and self.controller is None:
            self.model_path, self.config = _load_run(args.model, args.algo)
            self.backend = args.backend or self.config.get("backend", "sumo")
            self.scenario: Scenario = load_scenario(args.scenario or self.config.get("scenario", "roundabout"))
            self.env_options = dict(self.config.get("env") or {})
            self.family = int(self.config.get("seed", 0))
            self.label = args.label or self.config["algo"]
        elif args.policy is not None and self.controller is None:
            self.policy_spec = args.policy
            self.policy_object = import_policy(args.policy)
            self.backend = args.backend or "sumo"
            self.scenario = load_scenario(args.scenario or "roundabout")
            self.env_options = dict(getattr(self.policy_object, "env_options", None) or {})
            self.family = 0
            self.label = args.label or args.policy.rpartition(":")[2]
        else:
            self.backend = args.backend or "sumo"
            self.scenario = load_scenario(args.scenario or "roundabout")
            self.env_options = env_options_for(self.controller)
            self.family = 0
            self.label = (args.label if controller is None else None) or self.controller
        if args.seed is not None:
            self.family = args.seed
        self.privileged_options = privileged_options(self.env_options)
        if self.privileged_options and self.controller is None and not args.privileged:
            where = f"{args.model}'s run config" if self.policy_spec is None else f"--policy {self.policy_spec}"
            raise ConfigError(
                f"{where} sets {', '.join(f'{k}={self.env_options[k]!r}' for k in self.privileged_options)}: SUMO drives or "
                "protects the ego, so the result is privileged; evaluate it with --privileged (the row is then marked)"
            )
        if self.privileged_options and args.label is None and self.controller is None:
            self.label += f" (privileged: {', '.join(self.privileged_options)})"
        trained_with = bool(self.config.get("safety_layer", False))
        self.safety_layer = trained_with if args.safety_layer is None else args.safety_layer == "on"
        if self.safety_layer != trained_with and args.label is None:
            self.label += " + safety layer" if self.safety_layer else " without safety layer"

    def run(self, family: int, demand: float | None, out: Path) -> dict[str, Any]:
        args = self.args
        weights, weights_source = load_weights(args.weights)
        seeds.check_run_seed(family, "--seed (the test family)")
        seeds.episode_seed(args.split, family, args.episodes - 1)  # the whole family fits
        _check_out(out)
        options = dict(self.env_options)
        if demand is not None:
            options["demand_scale"] = demand
        env = make_env(
            self.backend, self.scenario, options, render_mode="rgb_array" if args.video else None, safety_layer=self.safety_layer
        )
        interrupted = False
        blocked: list[int] = []
        try:
            if self.policy_spec is not None:
                policy = make_policy(self.policy_spec, self.policy_object, env)
            elif self.controller is None:
                policy = load_model(self.model_path, self.config["algo"], env)
            else:
                policy = make_controller(self.controller, env)
            try:
                episodes, samples, media = run_episodes(
                    env,
                    policy,
                    lambda k: seeds.episode_seed(args.split, family, k),
                    args.episodes,
                    deterministic=not args.stochastic,
                    progress=not args.no_progress,
                    out=out,
                    video=args.video,
                    plots=args.plots,
                    title=f"{self.label} on {self.scenario.name} ({self.backend})",
                    blocked=blocked,
                )
            except _Interrupted as stop:
                episodes, samples, media, interrupted = stop.episodes, stop.samples, stop.media, True
        finally:
            env.close()
        if not episodes and blocked and not interrupted:
            demand_text = f" at demand x{demand:g}" if demand is not None else ""
            raise EntryBlocked(
                f"every one of the {len(blocked)} episodes{demand_text} had its entry blocked by traffic: the road cannot "
                "carry this demand (no episode ran; lower --demand)"
            )
        if not episodes:
            raise KeyboardInterrupt
        result = aggregate(episodes, weights, samples)
        result.update(
            {
                "label": self.label,
                "algo": self.config.get("algo"),
                "controller": self.controller,
                "policy": self.policy_spec,
                "privileged": bool(
                    (self.controller is not None and is_privileged(self.controller))
                    or self.privileged_options
                    or getattr(policy, "privileged", False)
                ),
                "privileged_options": self.privileged_options,
                "safety_layer": self.safety_layer,
                "safety_layer_settings": safety.settings() if self.safety_layer else None,
                "model": str(args.model) if self.controller is None and self.policy_spec is None else None,
                "train_backend": self.config.get("backend"),
                "train_scenario": load_scenario(self.config["scenario"]).name if "scenario" in self.config else None,
                "train_seed": self.config.get("seed"),
                "recipe": recipe_id(self.config) if self.config else None,
                "model_timesteps": _model_steps(self.model_path) if self.config else None,
                "backend": self.backend,
                "scenario": self.scenario.name,
                "seed": family,
                "split": args.split,
                "demand_scale": demand if demand is not None else float(options.get("demand_scale", 1.0)),
                "weights": weights,
                "weights_source": weights_source,
                "deterministic": not args.stochastic,
                "interrupted": interrupted,
                "blocked_entries": len(blocked),
                "blocked_seeds": blocked,
                "media": [str(p.relative_to(out)) for p in media],
                "episode_records": records_as_dicts(episodes),
            }
        )
        write_text(out / "eval.json", json.dumps(result, indent=2) + "\n")
        what = f"{result['episodes']} {args.split} episodes" + (" (interrupted)" if interrupted else "")
        if blocked:
            what += f" ({len(blocked)} more had their entry blocked by traffic: not episodes, not scored)"
        demand_text = f", demand x{demand:g}" if demand is not None else ""
        table = markdown_table(result, f"{self.label} on {self.scenario.name} ({self.backend}{demand_text}), {what}")
        write_text(out / "eval.md", table)
        print(table)
        print(f"written: {out / 'eval.json'}, {out / 'eval.md'}")
        if interrupted:
            raise KeyboardInterrupt
        return result

    def default_out(self) -> Path:
        name = f"{self.scenario.name}-{self.backend}" + ("-validation" if self.args.split == "validation" else "")
        if self.policy_spec is not None:
            return Path("runs") / "custom" / name / self.label.replace("/", "_")
        if self.controller is None:
            run = self.args.model if self.args.model.is_dir() else self.args.model.parent
            return run / "eval" / name
        return Path("runs") / "baselines" / name / self.controller


def evaluate(args: argparse.Namespace) -> dict[str, Any]:
    """One evaluation (a model or ``--controller``, one family, one demand); returns its result."""
    _check_args(args)
    evaluation = Evaluation(args)
    out = args.out or evaluation.default_out()
    return evaluation.run(evaluation.family, parse_demands(args.demand)[0], out)


def evaluate_all(args: argparse.Namespace) -> list[dict[str, Any]]:
    """Every (model or baseline) x test family x demand of the arguments; one folder each."""
    _check_args(args)
    demands = parse_demands(args.demand)
    names: list[str | None] = list(BASELINES) if args.baselines else [args.controller]
    if args.baselines and (args.backend or "sumo") != "sumo":
        names.remove("sumo-driver")  # SUMO's own driver has no highway-env counterpart
    results = []
    for name in names:
        evaluation = Evaluation(args, controller=name) if args.baselines else Evaluation(args)
        families = args.seeds if args.seeds is not None else [evaluation.family]
        if args.families is not None:
            families = [evaluation.family + k for k in range(args.families)]
            seeds.check_run_seed(families[-1], f"--families {args.families} from family {evaluation.family}: the last family")
        root = _root(args, evaluation)
        for family in families:
            for demand in demands:
                out = root
                if args.baselines:
                    out = out / name
                if len(families) > 1 or args.seeds is not None or args.families is not None:
                    out = out / f"s{family}"
                if args.demand is not None:
                    out = out / f"demand-{demand:g}"
                results.append(evaluation.run(family, demand, out))
    return results


def _check_out(out: Path) -> None:
    """The output folder can be written, checked before any episode runs (not after all of them)."""
    for parent in (out, *out.parents):
        if parent.exists() and not parent.is_dir():
            raise ConfigError(f"--out {out}: {parent} is a file, not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"--out {out}: cannot be created ({exc.strerror or exc})") from exc
    if not os.access(out, os.W_OK):
        raise ConfigError(f"--out {out}: not writable")


def _root(args: argparse.Namespace, evaluation: Evaluation) -> Path:
    """The folder an evaluation's results go under: --out, else the model's (or the baselines') own."""
    return args.out or (evaluation.default_out().parent if args.baselines else evaluation.default_out())


def _check_args(args: argparse.Namespace) -> None:
    given = sum(x is not None and x is not False for x in (args.model, args.controller, args.baselines or None, args.policy))
    if given != 1:
        raise ConfigError("give a run folder / model file, --controller NAME, --policy MODULE:ATTRIBUTE or --baselines (one)")
    if args.episodes < 1:
        raise ConfigError(f"--episodes must be >= 1, got {args.episodes}")
    if args.video < 0 or args.plots < 0:
        raise ConfigError("--video and --plots take a number of episodes >= 0")
    if args.seed is not None and args.seeds is not None:
        raise ConfigError("give --seed or --seeds, not both")
    if args.families is not None:
        if args.seeds is not None:
            raise ConfigError("give --seeds (the families themselves) or --families N, not both")
        if not 1 <= args.families <= MAX_FAMILIES:
            raise ConfigError(f"--families must be in [1, {MAX_FAMILIES}], got {args.families}")
    if len(set(args.seeds or [])) != len(args.seeds or []):
        raise ConfigError(f"--seeds names a family twice: {' '.join(map(str, args.seeds))}")
    for family in args.seeds or []:
        seeds.check_run_seed(family, "--seeds (test families)")
    load_weights(args.weights)  # a bad weights file fails now, not after the first evaluation


def import_policy(spec: str) -> Any:
    """The object ``module:attribute`` names (``module`` importable, or a ``.py`` file), or a one-line error."""
    import importlib
    import importlib.util

    module_name, sep, attribute = spec.rpartition(":")
    if not sep or not module_name or not attribute:
        raise ConfigError(f"--policy takes MODULE:ATTRIBUTE (e.g. my_drivers:careful), got {spec!r}")
    try:
        if module_name.endswith(".py"):
            path = Path(module_name)
            if not path.is_file():
                raise ConfigError(f"--policy {spec}: no file {path}")
            loaded = importlib.util.spec_from_file_location(path.stem, path)
            module = importlib.util.module_from_spec(loaded)  # type: ignore[arg-type]
            loaded.loader.exec_module(module)  # type: ignore[union-attr]
        else:
            module = importlib.import_module(module_name)
    except ConfigError:
        raise
    except ImportError as exc:
        raise ConfigError(f"--policy {spec}: cannot import {module_name!r} ({one_line(exc, 200)})") from exc
    except Exception as exc:  # noqa: BLE001 - the user's module failed while importing: say so in one line
        reason = f"{type(exc).__name__}: {one_line(exc, 200)}"
        raise ConfigError(f"--policy {spec}: importing {module_name!r} failed ({reason})") from exc
    if not hasattr(module, attribute):
        raise ConfigError(f"--policy {spec}: module {module_name!r} has no attribute {attribute!r}")
    return getattr(module, attribute)


def make_policy(spec: str, target: Any, env: Any) -> Any:
    """The driver ``target`` is (an object with ``predict``) or makes (a class or callable, given the env when it takes
    an argument)."""
    policy = target
    if isinstance(target, type) or not callable(getattr(target, "predict", None)):
        if not callable(target):
            raise ConfigError(f"--policy {spec}: {type(target).__name__} object has no predict() and is not callable")
        import inspect

        try:
            takes_env = bool(inspect.signature(target).parameters)
        except (TypeError, ValueError):  # a builtin without a signature: give it the env
            takes_env = True
        try:
            policy = target(env) if takes_env else target()
        except Exception as exc:  # noqa: BLE001 - the user's factory failed: one line naming it
            reason = f"{type(exc).__name__}: {one_line(exc, 200)}"
            raise ConfigError(f"--policy {spec}: calling it with the env failed ({reason})") from exc
    if not callable(getattr(policy, "predict", None)):
        raise ConfigError(f"--policy {spec}: {type(policy).__name__} has no predict(obs, state, episode_start, deterministic)")
    return _CheckedPolicy(spec, policy)


class _CheckedPolicy:
    """A user's driver whose answers are checked: predict must return (action, state) with an action of the env's shape."""

    def __init__(self, spec: str, policy: Any):
        self.spec, self.policy = spec, policy
        self.privileged = bool(getattr(policy, "privileged", False))

    def predict(self, obs: Any, state: Any = None, episode_start: Any = None, deterministic: bool = True) -> tuple[Any, Any]:
        try:
            out = self.policy.predict(obs, state=state, episode_start=episode_start, deterministic=deterministic)
        except Exception as exc:  # noqa: BLE001 - the user's driver failed: one line naming it
            raise ConfigError(f"--policy {self.spec}: predict() failed ({type(exc).__name__}: {one_line(exc, 200)})") from exc
        if not (isinstance(out, tuple) and len(out) == 2):
            raise ConfigError(f"--policy {self.spec}: predict() must return (action, state), got {type(out).__name__}")
        action = np.asarray(out[0], dtype=np.float32)
        if action.shape != (2,):
            raise ConfigError(f"--policy {self.spec}: predict() returned an action of shape {action.shape}, expected (2,)")
        return action, out[1]


def _recheck_reset(env: Any) -> None:
    """After a reset that raised: Gymnasium's passive checker counts its first reset as done though it returned
    nothing, and its first step would then fail; let it check the next reset instead."""
    from gymnasium.wrappers import PassiveEnvChecker

    while env is not None:
        if isinstance(env, PassiveEnvChecker) and not env.checked_step:
            env.checked_reset = False
        env = getattr(env, "env", None)


class _Interrupted(KeyboardInterrupt):
    """Ctrl-C during :func:`run_episodes`, carrying the episodes finished before it (a KeyboardInterrupt still)."""

    def __init__(self, episodes: list, samples: list, media: list):
        super().__init__()
        self.episodes, self.samples, self.media = episodes, samples, media


def run_episodes(
    env: Any,
    policy: Any,
    episode_seed: Any,
    n: int,
    deterministic: bool,
    progress: bool,
    out: Path | None = None,
    video: int = 0,
    plots: int = 0,
    title: str = "",
    blocked: list[int] | None = None,
    on_step: Any = None,
) -> tuple[list, list, list[Path]]:
    """The episode loop of every evaluation (``evaluate``, training's validation, the tools): ``n`` episodes of
    ``policy`` (anything with SB3's ``predict``) on ``env``, episode ``k`` reset with ``episode_seed(k)`` and recorded
    under that seed; (episode records, their step samples, media written under ``out``: the first ``video`` episodes
    as GIFs, the first ``plots`` as trajectory plots). With a ``blocked`` list, an episode whose entry stays blocked by
    traffic (:class:`~sumo_env.errors.EntryBlocked`, before the policy acts) is no episode: its seed is appended
    there and the loop goes on; without one it is raised. ``on_step(k, obs, action, info)``, when given, sees every
    step of episode ``k``: the observation the action was chosen on, the action, the step's info."""
    from tqdm.auto import tqdm

    from agents import plots as plotting

    if (video or plots) and out is None:
        raise UsageError("run_episodes: video or plots need an out folder")
    episodes: list = []
    samples: list = []
    media: list[Path] = []
    bar = tqdm(range(n), unit="episode", disable=not progress, mininterval=0.5 if sys.stderr.isatty() else 10.0)
    try:
        for k in bar:
            try:
                obs, info = env.reset(seed=episode_seed(k))
            except EntryBlocked:
                if blocked is None:
                    raise
                blocked.append(episode_seed(k))
                _recheck_reset(env)
                continue
            recorder = EpisodeRecorder(episode_seed(k), info, trace=k < plots)
            images = [env.render()] if k < video else None
            done = False
            while not done:
                action, _ = policy.predict(obs, deterministic=deterministic)
                seen = obs
                obs, reward, terminated, truncated, info = env.step(action)
                if on_step is not None:
                    on_step(k, seen, action, info)
                recorder.add(reward, info, terminated, truncated)
                if images is not None:
                    images.append(env.render())
                done = terminated or truncated
            episodes.append(recorder.finish())
            samples.append(recorder.samples)
            if images is not None or recorder.trace is not None:
                (out / "media").mkdir(parents=True, exist_ok=True)
            if images is not None:
                media.append(plotting.write_gif(images, out / "media" / f"episode{k}.gif", fps=env.metadata["render_fps"]))
            if recorder.trace is not None:
                name = f"{title}, test episode {k} ({info.get('time', 0):.0f} s)"
                road = env.unwrapped.backend.road_geometry()
                media.append(plotting.plot_trajectory(recorder.trace, road, out / "media" / f"episode{k}-trajectory.png", name))
                media.append(plotting.plot_series(recorder.trace, out / "media" / f"episode{k}-series.png", name))
            successes = sum(e.success for e in episodes)
            bar.set_postfix(success=f"{successes}/{len(episodes)}", collisions=sum(e.collided for e in episodes), refresh=False)
    except KeyboardInterrupt:
        bar.close()
        raise _Interrupted(episodes, samples, media) from None
    return episodes, samples, media


def robustness_plot(results: list[dict[str, Any]], out: Path) -> Path:
    """Success rate and driving score against demand, one line per model or baseline (mean over test families)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    labels = list(dict.fromkeys(r["label"] for r in results))
    for label in labels:
        mine = [r for r in results if r["label"] == label]
        demands = sorted({r["demand_scale"] for r in mine})
        for ax, key in zip(axes, ("success_rate", "driving_score"), strict=True):
            values = [np.mean([r[key] for r in mine if r["demand_scale"] == d]) for d in demands]
            style = "--" if mine[0].get("privileged") else "-"
            ax.plot(demands, values, style, marker="o", label=label + (" (privileged)" if mine[0].get("privileged") else ""))
    for ax, name in zip(axes, ("success rate", "driving score"), strict=True):
        ax.set_xlabel("demand (x the scenario's traffic)")
        ax.set_ylabel(name)
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=8)
    first = results[0]
    fig.suptitle(f"Robustness to traffic: {first['scenario']} ({first['backend']}), {first['episodes']} episodes per point")
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out


def _interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    import signal
    import threading

    # Ctrl-C and a polite kill stop the evaluation with the finished episodes written, even when started from a shell
    # that ignores SIGINT for background jobs (nohup, CI)
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, _interrupt)
        signal.signal(signal.SIGTERM, _interrupt)
    return run_cli("evaluate", lambda: _main(args), interrupted="the episodes finished so far are written")


def _main(args: argparse.Namespace) -> None:
    if not args.baselines and args.seeds is None and args.demand is None and args.families is None:
        evaluate(args)
        return
    results = evaluate_all(args)
    from agents import compare

    if len(results) > 1:
        print(compare.markdown(compare.table_from_results(results)))
        if args.demand is not None:  # beside the results it plots (the model's own eval folder, or the baselines')
            first = Evaluation(args, controller=BASELINES[0]) if args.baselines else Evaluation(args)
            print(f"written: {robustness_plot(results, _root(args, first) / 'robustness.png')}")


if __name__ == "__main__":
    sys.exit(main())
