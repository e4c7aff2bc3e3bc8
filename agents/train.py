"""``train``: DDPG, PPO (stable-baselines3) or TRPO (sb3-contrib) on either backend.

A run folder holds the resolved ``config.yaml`` (:class:`agents.runconfig.RunConfig`),
``model.zip``, ``monitor.csv`` (every episode), ``checkpoints/`` (with ``pretrained.zip``,
the imitation warm start before any RL, when the run has one), TensorBoard logs in
``tb/``, and ``curve.png`` with the episode at which the reward stabilises
(``curve.json``, ``training.json``). Models and checkpoints are written atomically.
``--resume DIR`` continues a run's step count from its newest valid model; Ctrl-C saves
the model before exiting. An existing run folder is never overwritten unless ``--force``.

Example::

    train --backend sumo --algo trpo --scenario roundabout --total-timesteps 200000 --seed 0 --n-envs 2
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import os
import platform
import re
import shutil
import signal
import sys
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

from agents import algorithms, atomic, runconfig, seeds
from agents.atomic import is_valid_zip, save_model, saved_steps, write_text, write_with
from agents.envs import env_factory
from agents.runconfig import VEC_ENVS, RunConfig, algorithm_class
from agents.vecenv import WorkerError
from sumo_env.backends import BACKENDS
from sumo_env.cli import one_line, run_cli
from sumo_env.errors import ConfigError
from sumo_env.scenarios import load_scenario

#: Run options and their defaults: the run's identity here, every other default from :class:`RunConfig`'s own fields
#: (one source; the help texts below read this table). ``None`` in the parser tells "not given" (``--resume`` refuses
#: contradictions).
DEFAULTS = {
    "backend": "sumo",
    "algo": "ppo",
    "scenario": "roundabout",
    **{
        f.name: f.default
        for f in dataclasses.fields(RunConfig)
        if f.name
        in ("seed", "n_envs", "vec_env", "egos", "layout", "total_timesteps", "checkpoint_freq", "eval_freq", "eval_episodes")
    },
}
#: What a run folder holds; ``--force`` removes these (and only these) before training anew.
RUN_FILES = (
    "config.yaml",
    "model.zip",
    "monitor.csv",
    "training.json",
    "curve.png",
    "curve.json",
    "lagrangian.json",
    "validation.json",
)
RUN_FOLDERS = ("checkpoints", "tb", "eval", "selection", "selected", "best")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="train", description="Train an agent on the roundabout driving task.")
    p.add_argument("--backend", choices=BACKENDS, help=f"simulator (default {DEFAULTS['backend']})")
    p.add_argument("--algo", choices=algorithms.names(), help=f"algorithm (default {DEFAULTS['algo']})")
    p.add_argument("--scenario", help=f"a shipped scenario's name or a path (default {DEFAULTS['scenario']})")
    p.add_argument(
        "--total-timesteps",
        type=int,
        help=f"env steps in all (default {DEFAULTS['total_timesteps']}; with --resume: a new total, else the run's own)",
    )
    p.add_argument("--seed", type=int, help=f"run seed in [0, {seeds.MAX_RUN_SEED}) (default {DEFAULTS['seed']})")
    p.add_argument(
        "--n-envs", type=int, help=f"parallel envs; >1 runs worker processes (see --vec-env; default {DEFAULTS['n_envs']})"
    )
    p.add_argument(
        "--egos",
        type=int,
        help="automated vehicles per SUMO simulation, each a training env of its own "
        f"(PPO/TRPO; default {DEFAULTS['egos']}: the single-ego env)",
    )
    p.add_argument(
        "--layout",
        choices=("shared", "tiled"),
        help="with --egos: the slots among one network's human drivers (shared) or each in its own copy of the network "
        f"(tiled; default {DEFAULTS['layout']})",
    )
    p.add_argument(
        "--vec-env",
        choices=VEC_ENVS,
        help=f"hybrid: env 0 in this process, the rest in workers, PPO/TRPO rollouts collected in all envs at "
        f"once (faster); subproc: every env in a worker, lock-step (default {DEFAULTS['vec_env']})",
    )
    p.add_argument(
        "--config", type=Path, help="YAML with hyperparams/env/pretrain overrides, or a shipped config's name (e.g. teacher)"
    )
    p.add_argument("--out", type=Path, help="run folder (default runs/<scenario>-<backend>-<algo>-s<seed>)")
    p.add_argument("--force", action="store_true", help="replace the run already in the run folder")
    p.add_argument(
        "--checkpoint-freq", type=int, help=f"env steps between checkpoints, 0 for none (default {DEFAULTS['checkpoint_freq']})"
    )
    p.add_argument(
        "--eval-freq",
        type=int,
        help=f"env steps between validation evaluations, best model kept in best/ (default {DEFAULTS['eval_freq']}: none)",
    )
    p.add_argument("--eval-episodes", type=int, help=f"validation episodes per evaluation (default {DEFAULTS['eval_episodes']})")
    p.add_argument("--resume", type=Path, metavar="DIR", help="continue the run in DIR up to --total-timesteps")
    p.add_argument(
        "--init-from",
        type=Path,
        metavar="MODEL",
        help="start the policy from a trained model (a run folder, a model folder or a zip) of the same algorithm and "
        "observation: fine-tuning it on this run's recipe",
    )
    p.add_argument("--torch-threads", type=int, default=1, help="torch CPU threads (small MLPs: 1 is fastest)")
    p.add_argument(
        "--privileged",
        action="store_true",
        help="allow env options that let SUMO drive or protect the ego "
        "(sumo_safety, autopilot); the run's results are marked privileged",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def _value(args: argparse.Namespace, name: str) -> Any:
    given = getattr(args, name)
    return DEFAULTS[name] if given is None else given


def run_dir_for(config: RunConfig) -> Path:
    return Path("runs") / f"{config.scenario_object.name}-{config.backend}-{config.algo}-s{config.seed}"


def _versions() -> dict[str, str]:
    import gymnasium
    import sb3_contrib
    import stable_baselines3
    import torch

    import sumo_env

    return {
        "python": platform.python_version(),
        "sumo_env": sumo_env.__version__,
        "gymnasium": gymnasium.__version__,
        "stable_baselines3": stable_baselines3.__version__,
        "sb3_contrib": sb3_contrib.__version__,
        "torch": str(torch.__version__),
    }


def _make_vec_env(config: RunConfig, run_dir: Path, seed: int) -> Any:
    from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor

    from agents.vecenv import HybridVecEnv, TimedSubprocVecEnv

    if config.egos > 1:
        from agents.slots import SlotShards, SlotVecEnv

        wrappers = {
            "safety_layer": config.safety_layer,
            "objective": config.objective,
            "safety_penalty": config.safety_penalty,
            "lagrangian": config.lagrangian,
            "layout": config.layout,
            "tile_demand": config.tile_demand,
        }
        if config.n_envs > 1:
            venv = SlotShards(config.n_envs, config.egos, config.scenario_object, config.env, **wrappers)
        else:
            venv = SlotVecEnv(config.egos, config.scenario_object, config.env, **wrappers)
        venv.seed(seed)
        return VecMonitor(venv, filename=str(run_dir / "monitor.csv"), info_keywords=("is_success",))
    n = config.n_envs
    factories = [
        env_factory(
            config.backend,
            config.scenario_object,
            config.env,
            rank=i,
            safety_layer=config.safety_layer,
            objective=config.objective,
            safety_penalty=config.safety_penalty,
            lagrangian=config.lagrangian,
        )
        for i in range(n)
    ]
    if config.vec_env == "hybrid" and algorithms.get(config.algo).on_policy:  # one env too: its rollouts go the fast way (vecenv)
        venv = HybridVecEnv(factories)
    elif n == 1:
        venv = DummyVecEnv(factories)
    elif config.vec_env == "hybrid":
        venv = HybridVecEnv(factories)
    else:
        venv = TimedSubprocVecEnv(factories)
    venv.seed(seed)
    return VecMonitor(venv, filename=str(run_dir / "monitor.csv"), info_keywords=("is_success",))


def _new_model(config: RunConfig, venv: Any, run_dir: Path) -> Any:
    algorithm = algorithms.get(config.algo)
    cls = algorithm.sb3_class()
    params = algorithm.sb3_kwargs(config.hyperparams, venv.action_space.shape[0])  # our keys -> SB3 objects
    policy = params.pop("policy", "MlpPolicy")
    if config.egos > 1:  # the recipe's rollout, shared by the slots: the same update cadence at any --egos
        params["n_steps"] = config.slot_steps
    per_action = mean_init = None
    kwargs = params.get("policy_kwargs")
    if isinstance(kwargs, dict):
        kwargs = dict(kwargs)
        if "features_extractor" in kwargs:  # the project's key, not SB3's: a name of agents.extractors.EXTRACTORS
            from agents import extractors
            from sumo_env.observation import first_neighbour_row

            ego_rows = first_neighbour_row(config.env_config())
            kwargs.update(extractors.policy_kwargs(kwargs.pop("features_extractor"), ego_rows))
        kwargs.pop("init_from_log_std", None)  # the project's key, applied by start_from
        if "action_mean_init" in kwargs:  # the project's key, not SB3's: where the Gaussian's mean starts
            mean_init = [float(v) for v in kwargs.pop("action_mean_init")]
        if kwargs.pop("split_actions", False):  # the project's key: one actor network per action dimension (PPO/TRPO)
            from agents.split_actor import SplitActorPolicy

            policy = SplitActorPolicy
        if isinstance(kwargs.get("log_std_init"), list):  # one log std per action dimension
            per_action = [float(v) for v in kwargs["log_std_init"]]
            kwargs["log_std_init"] = sum(per_action) / len(per_action)
        params["policy_kwargs"] = kwargs
    try:
        model = cls(policy, venv, seed=config.seed, tensorboard_log=str(run_dir / "tb"), device="cpu", verbose=0, **params)
    except (AssertionError, TypeError, ValueError) as exc:  # a combination SB3 refuses (e.g. n_steps x n_envs < 2)
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise ConfigError(f"hyperparameters refused by {cls.__name__}: {reason}") from exc
    if per_action is not None:
        _start_gaussian(model, cls, "log_std_init as a list", per_action, lambda policy: policy.log_std)
    if mean_init is not None:
        _start_gaussian(model, cls, "action_mean_init", mean_init, lambda policy: policy.action_net.bias)
    return model


def _start_gaussian(model: Any, cls: type, key: str, values: list[float], tensor_of: Any) -> None:
    """Copy ``values`` (one per action dimension) into the tensor ``tensor_of(policy)`` of PPO/TRPO's Gaussian policy
    (its log std, its action layer's bias), or refuse ``policy_kwargs.<key>`` in one line for a policy without one."""
    gaussian = getattr(model.policy, "log_std", None) is not None
    tensor = tensor_of(model.policy) if gaussian else None
    if tensor is None or tuple(tensor.shape) != (len(values),):
        raise ConfigError(
            f"hyperparams.policy_kwargs.{key} needs a Gaussian policy with {len(values)} action "
            f"dimensions (PPO, TRPO); {cls.__name__} has none"
        )
    import torch

    with torch.no_grad():
        tensor.copy_(torch.tensor(values, dtype=tensor.dtype))


#: Env options that give the observation and the action their meaning: a model fine-tuned with ``--init-from`` must
#: have been trained with the same (the backend, the scenario and the reward may differ).
MEANING_OPTIONS = (
    "observation",
    "neighbours",
    "coordinates",
    "sensing_radius",
    "position_scale",
    "speed_scale",
    "max_speed",
    "control_period",
    "steering_mode",
    "throttle_mode",
    "target_speed_time",
)


def start_from(model: Any, config: RunConfig, venv: Any) -> None:
    """``--init-from``: copy the policy of the trained model ``config.init_from`` into the new ``model`` (its
    optimiser starts afresh, with this run's learning rate), or refuse in one line: no config beside it, another
    algorithm, other observation or action options or spaces, a privileged model into a run that is not."""
    from agents.evaluate import check_spaces, model_location, saved_algo

    given = Path(config.init_from)
    model_path, home = model_location(given)
    if not model_path.is_file():
        raise ConfigError(f"--init-from {given}: no model there (a run folder, a model folder or a model zip)")
    if not (home / "config.yaml").is_file():
        raise ConfigError(f"--init-from {given}: no config.yaml beside it (the options the model was trained with)")
    source = runconfig.load(home)
    saved = saved_algo(model_path)
    if source.algo != config.algo or (saved is not None and saved != config.algo):
        raise ConfigError(f"--init-from {given}: a {(saved or source.algo).upper()} model, not {config.algo.upper()}")
    if source.privileged and not config.privileged:
        raise ConfigError(f"--init-from {given}: a privileged run's model; train with --privileged (results marked privileged)")
    mine, theirs = config.env_config(), source.env_config()
    pairs = [(k, getattr(theirs, k), getattr(mine, k)) for k in MEANING_OPTIONS]
    differ = [f"{k} {theirs!r} (here {mine!r})" for k, theirs, mine in pairs if theirs != mine]
    if differ:
        raise ConfigError(f"--init-from {given}: trained with other observation/action options: {', '.join(differ)}")
    try:
        trained = algorithm_class(config.algo).load(model_path, device="cpu")
    except Exception as exc:  # noqa: BLE001 - SB3 raises anything from zipfile, pickle or torch on a bad file
        raise ConfigError(f"--init-from {given}: not a readable {config.algo.upper()} model ({one_line(exc, 200)})") from exc
    check_spaces(trained, venv, model_path)
    try:
        model.policy.load_state_dict(trained.policy.state_dict())
    except RuntimeError as exc:  # another net_arch
        raise ConfigError(f"--init-from {given}: its policy does not fit this run's ({one_line(exc, 200)})") from exc
    log_std = (config.hyperparams.get("policy_kwargs") or {}).get("init_from_log_std")
    if log_std is not None:  # the copied policy goes on with this exploration instead of its own
        values = [float(v) for v in log_std] if isinstance(log_std, list) else [float(log_std)] * venv.action_space.shape[0]
        _start_gaussian(model, type(model), "init_from_log_std", values, lambda policy: policy.log_std)


def _prepare_new_run(args: argparse.Namespace) -> tuple[RunConfig, Path]:
    scenario = load_scenario(_value(args, "scenario"))
    config = runconfig.build(
        _value(args, "algo"),
        _value(args, "backend"),
        scenario,
        args.config,
        seed=_value(args, "seed"),
        total_timesteps=_value(args, "total_timesteps"),
        n_envs=_value(args, "n_envs"),
        vec_env=_value(args, "vec_env"),
        egos=_value(args, "egos"),
        layout=_value(args, "layout"),
        checkpoint_freq=_value(args, "checkpoint_freq"),
        eval_freq=_value(args, "eval_freq"),
        eval_episodes=_value(args, "eval_episodes"),
        privileged=args.privileged,
        init_from=None if args.init_from is None else str(args.init_from),
    )
    run_dir = args.out if args.out is not None else run_dir_for(config)
    if run_dir.exists() and not run_dir.is_dir():
        raise ConfigError(f"run folder {run_dir} is a file")
    if run_dir.is_dir() and any(p.name != LOCK_FILE for p in run_dir.iterdir()):
        if not runconfig.is_run_folder(run_dir):
            raise ConfigError(f"run folder {run_dir} holds files that are not a run of train: choose a new --out")
        if not args.force:
            raise ConfigError(
                f"run folder {run_dir} holds a run already: continue it with --resume {run_dir}, "
                "replace it with --force, or choose a new --out"
            )
        _clear_run(run_dir)
    return config, run_dir


def _clear_run(run_dir: Path) -> None:
    for name in (*RUN_FILES, runconfig.RUN_MARKER):
        (run_dir / name).unlink(missing_ok=True)
    for path in run_dir.glob("part*.monitor.csv"):
        path.unlink()
    for name in RUN_FOLDERS:
        shutil.rmtree(run_dir / name, ignore_errors=True)


def _check_resume_flags(args: argparse.Namespace, config: RunConfig) -> None:
    """``--resume`` continues the run as it was configured: a flag that says otherwise is refused."""
    stored = {
        "algo": config.algo,
        "backend": config.backend,
        "seed": config.seed,
        "n_envs": config.n_envs,
        "vec_env": config.vec_env,
        "egos": config.egos,
        "layout": config.layout,
        "checkpoint_freq": config.checkpoint_freq,
        "eval_freq": config.eval_freq,
        "eval_episodes": config.eval_episodes,
    }
    for name, value in stored.items():
        given = getattr(args, name)
        if given is not None and given != value:
            flag = "--" + name.replace("_", "-")
            raise ConfigError(
                f"--resume {args.resume}: {flag} {given} contradicts the run's {value} (resume continues as configured)"
            )
    if args.scenario is not None and load_scenario(args.scenario).spec != config.scenario:
        raise ConfigError(f"--resume {args.resume}: --scenario {args.scenario} is not the run's scenario {config.scenario}")
    for flag, given in (
        ("--config", args.config),
        ("--out", args.out),
        ("--force", args.force or None),
        ("--privileged", args.privileged or None),
        ("--init-from", args.init_from),
    ):
        if given is not None:
            raise ConfigError(f"--resume {args.resume}: {flag} cannot be combined with --resume")


def latest_model(run_dir: Path) -> Path:
    """The newest complete model of a run (final model or checkpoint, by step); a truncated one is skipped, saying so."""
    candidates = [(_steps_of(p), p) for p in run_dir.glob("checkpoints/model_*_steps.zip")]
    if (run_dir / "model.zip").exists():
        # the steps the model itself recorded: training.json lags behind when a session ended in an error
        # (a worker died) after the model was saved
        steps = saved_steps(run_dir / "model.zip")
        if steps < 0:
            summary = run_dir / "training.json"
            try:
                steps = json.loads(summary.read_text())["timesteps"] if summary.is_file() else -1
            except (ValueError, KeyError, TypeError):
                steps = -1
        candidates.append((steps, run_dir / "model.zip"))
    for _steps, path in sorted(candidates, key=lambda c: (c[0], c[1].name == "model.zip"), reverse=True):
        if is_valid_zip(path):
            return path
        print(f"train: {path} is incomplete (a write cut short?): skipped", file=sys.stderr)
    raise ConfigError(f"--resume {run_dir}: no complete model.zip or checkpoint to continue from")


def _steps_of(path: Path) -> int:
    match = re.search(r"model_(\d+)_steps", path.name)
    return int(match.group(1)) if match else -1


#: More torch threads than this (4 per CPU) only slow training down; 100,000 crashed torch's thread pool.
MAX_TORCH_THREADS = 4 * (os.cpu_count() or 1)

#: A run folder's owner: the pid of the train process that writes it (removed when it ends).
LOCK_FILE = ".train.lock"


@contextlib.contextmanager
def run_lock(run_dir: Path) -> Any:
    """Hold ``run_dir`` for this process: a second train (or --resume) into it is refused in one line; the lock of a
    process that died (killed with SIGKILL) is taken over."""
    path = run_dir / LOCK_FILE
    for _attempt in range(2):
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            try:
                owner = int(path.read_text().strip() or "0")
            except (OSError, ValueError):
                owner = 0
            if owner > 0 and owner != os.getpid() and _alive(owner):
                raise ConfigError(
                    f"run folder {run_dir} is being written by another train (pid {owner}): wait for it, or stop it first"
                ) from None
            path.unlink(missing_ok=True)  # a stale lock: its process is gone
            continue
        except OSError as exc:
            raise ConfigError(f"run folder {run_dir}: cannot be written ({exc.strerror or exc})") from exc
        with os.fdopen(fd, "w") as handle:
            handle.write(f"{os.getpid()}\n")
        break
    else:
        raise ConfigError(f"run folder {run_dir}: could not take its lock {path}")
    try:
        yield
    finally:
        path.unlink(missing_ok=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    try:  # a zombie (a crashed train its parent has not reaped) answers kill(0) but writes nothing
        return Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[0] != "Z"
    except (OSError, IndexError):
        return True


def train(args: argparse.Namespace) -> Path:
    """Run (or resume) training; returns the run folder."""
    import torch

    if not 1 <= args.torch_threads <= MAX_TORCH_THREADS:
        raise ConfigError(f"--torch-threads must be in [1, {MAX_TORCH_THREADS}] (4 per CPU), got {args.torch_threads}")
    torch.set_num_threads(args.torch_threads)
    run_dir = args.resume if args.resume is not None else _run_dir_of(args)
    if run_dir.exists() and not run_dir.is_dir():
        raise ConfigError(f"run folder {run_dir} is a file")
    existed = run_dir.is_dir()
    try:
        run_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"run folder {run_dir}: cannot be created ({exc.strerror or exc})") from exc
    try:
        with run_lock(run_dir):
            return _train(args)
    except BaseException:
        if not existed and not (run_dir / "config.yaml").exists():  # a new run that never started: no stub left behind
            shutil.rmtree(run_dir, ignore_errors=True)
        raise


def _run_dir_of(args: argparse.Namespace) -> Path:
    """The folder a new run writes (the configuration is only built, and checked, inside the lock)."""
    if args.out is not None:
        return args.out
    scenario = load_scenario(_value(args, "scenario"))
    return Path("runs") / f"{scenario.name}-{_value(args, 'backend')}-{_value(args, 'algo')}-s{_value(args, 'seed')}"


def _train(args: argparse.Namespace) -> Path:
    if args.resume is not None:
        run_dir = args.resume
        config = runconfig.load(run_dir)
        _check_resume_flags(args, config)
        if args.total_timesteps is not None:  # else the run keeps the target it recorded
            config = config.updated(total_timesteps=args.total_timesteps)
        part = len(list(run_dir.glob("part*.monitor.csv"))) + 1
        if _warm_start_pending(config, run_dir):  # cut short during the imitation warm start: it starts again
            print(f"train: {run_dir} never finished its warm start: it starts again from an untrained policy")
            model_path = None
        else:
            model_path = latest_model(run_dir)
            if config.pretrain is not None and config.pretrain.anchor_steps > 0 and not (run_dir / DEMOS_FILE).is_file():
                raise ConfigError(
                    f"--resume {run_dir}: the run's cloning anchor needs the demonstrations of its warm start, which "
                    f"it did not keep ({DEMOS_FILE}, written by runs made since 2026-12-17): resuming would train "
                    "without the anchor; start the run again instead"
                )
    else:
        config, run_dir = _prepare_new_run(args)
        part, model_path = 0, None
    seed = seeds.training_seed(config.seed, part)
    config = config.updated(versions=_versions())
    run_dir.mkdir(parents=True, exist_ok=True)
    moved = None
    if args.resume is not None and (run_dir / "monitor.csv").exists():
        moved = run_dir / f"part{part}.monitor.csv"
        (run_dir / "monitor.csv").rename(moved)
    try:
        venv = _make_vec_env(config, run_dir, seed)
        cls = algorithm_class(config.algo)
        if model_path is not None:
            model = cls.load(model_path, env=venv, device="cpu", tensorboard_log=str(run_dir / "tb"))
            if model.num_timesteps >= config.total_timesteps:
                raise ConfigError(f"--resume {run_dir}: the run has {model.num_timesteps} steps already; ask for more")
        else:
            model = _new_model(config, venv, run_dir)
            if config.init_from is not None:
                start_from(model, config, venv)
    except BaseException:
        if "venv" in locals():
            venv.close()
        if moved is not None:  # a failed resume leaves the run as it found it
            (run_dir / "monitor.csv").unlink(missing_ok=True)
            moved.rename(run_dir / "monitor.csv")
        raise
    config.write(run_dir)
    return _learn(config, run_dir, venv, model, seed, args)


#: The warm start's demonstrations (observations and actions), kept for the cloning anchor of a resumed run.
DEMOS_FILE = "checkpoints/demonstrations.npz"


def _warm_start_pending(config: RunConfig, run_dir: Path) -> bool:
    """A run with an imitation warm start that never finished it (no ``checkpoints/pretrained.zip``)."""
    return config.pretrain is not None and not (run_dir / "checkpoints" / "pretrained.zip").is_file()


def _learn(config: RunConfig, run_dir: Path, venv: Any, model: Any, seed: int, args: argparse.Namespace) -> Path:
    from stable_baselines3.common.callbacks import CallbackList

    started = time.time()  # wall time includes the pretraining, as the monitor's episode times do
    pretrained = None
    resumed = args.resume is not None
    warm_start = _warm_start_pending(config, run_dir)
    interrupted = False
    demos = None
    try:
        if warm_start:
            pretrained, demos = _warm_start(config, run_dir, model, venv, progress=not args.no_progress)
            warm_start = False
        elif resumed and config.pretrain is not None and config.pretrain.anchor_steps > 0:
            with np.load(run_dir / DEMOS_FILE) as saved:
                demos = {"obs": saved["obs"], "actions": saved["actions"]}
        remaining = config.total_timesteps - model.num_timesteps
        callbacks = _callbacks(config, run_dir, resumed, demos, progress=not args.no_progress)
        if remaining > 0:
            model.learn(remaining, callback=CallbackList(callbacks), reset_num_timesteps=not resumed, tb_log_name=config.algo)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        if not warm_start:  # a warm start cut short leaves no model: --resume starts it again, evaluate finds none
            save_model(model, run_dir / "model.zip")
        try:
            venv.close()
        except (EOFError, BrokenPipeError, ConnectionResetError, OSError, WorkerError):  # workers already gone
            pass
    from agents.curves import plot_training_curve

    curve = plot_training_curve(run_dir, title=f"{config.algo.upper()} on {config.scenario_object.name} ({config.backend})")
    summary = {"timesteps": int(model.num_timesteps), "wall_time_s": time.time() - started, "interrupted": interrupted, **curve}
    if pretrained is not None:
        summary["pretrain"] = pretrained
    history = []
    if (run_dir / "training.json").exists():
        history = json.loads((run_dir / "training.json").read_text()).get("sessions", [])
    write_text(run_dir / "training.json", json.dumps({**summary, "sessions": [*history, summary]}, indent=2) + "\n")
    state = "interrupted: model saved" if interrupted else "done"
    if warm_start:
        state = "interrupted during the warm start (no model saved; --resume starts it again)"
    print(f"{state}: {model.num_timesteps} steps, {curve['episodes']} episodes, run folder {run_dir}/")
    if curve["stable_from_episode"] is not None:
        print(f"reward stable from episode {curve['stable_from_episode']} (curve: {run_dir / 'curve.png'})")
    if interrupted:
        raise KeyboardInterrupt
    return run_dir


def _callbacks(config: RunConfig, run_dir: Path, resumed: bool, demos: dict | None, progress: bool) -> list[Any]:
    """The run's callbacks, in order: the actor freeze, the cloning anchor, the multiplier, validation, checkpoints,
    progress."""
    from agents import callbacks as cb

    callbacks: list[Any] = [cb.Progress(config.total_timesteps, enabled=progress)]
    envs = config.n_envs * config.egos  # callbacks count vector steps, each one step of every env
    if config.checkpoint_freq > 0:
        callbacks.insert(0, cb.Checkpoint(max(1, config.checkpoint_freq // envs), run_dir / "checkpoints"))
    if config.eval_freq > 0:
        callbacks.insert(0, cb.Validation(config, run_dir, max(1, config.eval_freq // envs)))
    if config.lagrangian is not None:
        from agents.lagrangian import Multiplier, resumed_multiplier

        start = resumed_multiplier(run_dir, config.lagrangian) if resumed else Multiplier(config.lagrangian)
        callbacks.insert(0, cb.MultiplierUpdate(run_dir, start))
    if demos is not None and config.pretrain is not None and config.pretrain.anchor_steps > 0:
        callbacks.insert(0, cb.Anchor(demos, config.pretrain, config.seed))
    if config.pretrain is not None and config.pretrain.actor_frozen_rollouts > 0:
        # first: it keeps the actor as the rollout left it, before the anchor's steps and the update
        callbacks.insert(0, cb.ActorFreeze(config.pretrain.actor_frozen_rollouts))
    return callbacks


def _warm_start(config: RunConfig, run_dir: Path, model: Any, venv: Any, progress: bool) -> tuple[dict, dict | None]:
    """The imitation warm start of ``model``: its summary, and its demonstrations where the anchor needs them (kept
    in :data:`DEMOS_FILE` for a resumed run); ``checkpoints/pretrained.zip`` marks it done."""
    from agents.pretrain import pretrain

    cfg = config.pretrain
    assert cfg is not None  # called only for a run with a warm start (_warm_start_pending)
    # its length is its own, not a share of --total-timesteps: say so before it starts
    print(
        f"train: imitation warm start first ({cfg.dagger_rounds + 1} rounds of {cfg.steps} demonstration steps of "
        f"{cfg.controller}, not counted in --total-timesteps), then {config.total_timesteps} RL steps"
    )
    if config.egos > 1:  # the slots hold this process's libsumo simulation: the single-ego demonstrations elsewhere
        from agents.pretrain import pretrain_in_child

        pretrained = pretrain_in_child(model, config, progress=progress)
    else:
        pretrained = pretrain(model, config, progress=progress, env=_in_process_env(venv))
    demos = pretrained.pop("_demonstrations", None)
    if demos is not None and cfg.anchor_steps > 0:
        write_with(run_dir / DEMOS_FILE, lambda tmp: _save_demos(tmp, demos))
    save_model(model, run_dir / "checkpoints" / "pretrained.zip")  # the warm start, before any RL
    return pretrained, demos


def _save_demos(path: Path, demos: dict[str, np.ndarray]) -> None:
    with open(path, "wb") as f:
        np.savez(f, obs=demos["obs"], actions=demos["actions"])


def _in_process_env(venv: Any) -> Any:
    """The training env that lives in this process, if any (libsumo allows one simulation per process)."""
    from stable_baselines3.common.vec_env import DummyVecEnv

    from agents.vecenv import HybridVecEnv

    inner = getattr(venv, "venv", venv)  # under VecMonitor
    if isinstance(inner, HybridVecEnv):
        inner = inner.local
    return inner.envs[0] if isinstance(inner, DummyVecEnv) else None


_INTERRUPTED = threading.Event()


def _interrupt(signum: int, frame: Any) -> None:
    """The first Ctrl-C (or SIGTERM) stops training, which then saves the model and closes the workers (a few
    seconds at most); a second one while that runs is told to wait instead of cutting the save short."""
    if _INTERRUPTED.is_set():
        print("train: saving the model and closing the workers, a moment...", file=sys.stderr, flush=True)
        return
    _INTERRUPTED.set()
    if atomic.defer_interrupt():  # a model or checkpoint is being written: stop once it is complete
        return
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    # Ctrl-C (and a polite kill) must reach us as KeyboardInterrupt, so the model is saved, even when
    # we were started from a shell that ignores SIGINT for background jobs (nohup, CI)
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, _interrupt)
        signal.signal(signal.SIGTERM, _interrupt)
    _INTERRUPTED.clear()
    return run_cli("train", lambda: _main(args))


def _main(args: argparse.Namespace) -> int:
    try:
        train(args)
    except WorkerError as exc:  # the model is saved by then (train's finally)
        print(f"train: error: {one_line(exc, 300)}; the model is saved, --resume continues", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
