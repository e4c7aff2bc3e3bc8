"""``train``: DDPG, PPO (stable-baselines3) or TRPO (sb3-contrib) on either backend.

A run folder holds the resolved ``config.yaml``, ``model.zip``, ``monitor.csv`` (every
episode), ``checkpoints/``, TensorBoard logs in ``tb/``, and ``curve.png`` with the
episode at which the reward stabilises (``curve.json``). ``--resume DIR`` continues a
run's step count; Ctrl-C saves the model before exiting.

Example::

    train --backend sumo --algo trpo --scenario roundabout --total-timesteps 200000 --seed 0 --n-envs 2
"""

from __future__ import annotations

import argparse
import json
import platform
import signal
import sys
import threading
import time
from collections import deque
from pathlib import Path
from typing import Any

import yaml

from agents.envs import EVAL_SEED_BASE, env_factory
from agents.runconfig import ALGOS, algorithm_class, resolve
from sumo_env.backends import BACKENDS
from sumo_env.errors import ConfigError, SumoEnvError

RESUME_SEED_STRIDE = 10_000
VEC_ENVS = ("hybrid", "subproc")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="train", description="Train an agent on the roundabout driving task.")
    p.add_argument("--backend", choices=BACKENDS, default="sumo")
    p.add_argument("--algo", choices=ALGOS, default="ppo")
    p.add_argument("--scenario", default="roundabout", help="scenario name under networks/ or a path")
    p.add_argument("--total-timesteps", type=int, default=100_000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--n-envs", type=int, default=1, help="parallel envs; >1 runs worker processes (see --vec-env)")
    p.add_argument(
        "--vec-env",
        choices=VEC_ENVS,
        default="hybrid",
        help="hybrid: env 0 in this process, the rest in workers, PPO/TRPO rollouts collected in all envs at once "
        "(faster); subproc: every env in a worker, lock-step",
    )
    p.add_argument("--config", type=Path, help="YAML with hyperparams/env overrides")
    p.add_argument("--out", type=Path, help="run folder (default runs/<scenario>-<backend>-<algo>-s<seed>)")
    p.add_argument("--checkpoint-freq", type=int, default=20_000, help="env steps between checkpoints")
    p.add_argument("--resume", type=Path, metavar="DIR", help="continue the run in DIR up to --total-timesteps")
    p.add_argument("--torch-threads", type=int, default=1, help="torch CPU threads (small MLPs: 1 is fastest)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def _run_dir(args: argparse.Namespace) -> Path:
    if args.out is not None:
        return args.out
    name = Path(args.scenario).name.removesuffix(".net.xml").removesuffix(".toml")
    return Path("runs") / f"{name}-{args.backend}-{args.algo}-s{args.seed}"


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


def _config_from_args(args: argparse.Namespace) -> dict[str, Any]:
    algo, hyperparams, env_options, pretrain = resolve(args.algo, args.scenario, args.config)
    config = {
        "algo": algo,
        "backend": args.backend,
        "scenario": str(args.scenario),
        "seed": args.seed,
        "total_timesteps": args.total_timesteps,
        "n_envs": args.n_envs,
        "vec_env": args.vec_env,
        "checkpoint_freq": args.checkpoint_freq,
        "hyperparams": hyperparams,
        "env": env_options,
    }
    if pretrain is not None:
        config["pretrain"] = pretrain
    return config


def _make_vec_env(config: dict[str, Any], run_dir: Path, seed: int) -> Any:
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecMonitor

    from agents.vecenv import HybridVecEnv

    n = config["n_envs"]
    factories = [env_factory(config["backend"], config["scenario"], config["env"], rank=i) for i in range(n)]
    if n == 1:
        venv = DummyVecEnv(factories)
    elif config.get("vec_env", "subproc") == "hybrid":
        venv = HybridVecEnv(factories)
    else:
        venv = SubprocVecEnv(factories)
    venv.seed(seed)
    return VecMonitor(venv, filename=str(run_dir / "monitor.csv"), info_keywords=("is_success",))


def _new_model(config: dict[str, Any], venv: Any, run_dir: Path) -> Any:
    cls = algorithm_class(config["algo"])
    params = dict(config["hyperparams"])
    policy = params.pop("policy", "MlpPolicy")
    sigma = params.pop("action_noise_sigma", None)  # our one key beside SB3's (runconfig.EXTRA_KEYS)
    if sigma is not None:
        import numpy as np
        from stable_baselines3.common.noise import NormalActionNoise

        dim = venv.action_space.shape[0]
        params["action_noise"] = NormalActionNoise(np.zeros(dim), sigma * np.ones(dim))
    return cls(policy, venv, seed=config["seed"], tensorboard_log=str(run_dir / "tb"), device="cpu", verbose=0, **params)


def _progress_callback(total: int, enabled: bool) -> Any:
    from stable_baselines3.common.callbacks import BaseCallback

    class Progress(BaseCallback):
        """tqdm bar: steps, episodes, mean reward and success rate of the last 20 episodes."""

        def _on_training_start(self) -> None:
            from tqdm.auto import tqdm

            interval = 0.5 if sys.stderr.isatty() else 10.0  # a log file gets a line every 10 s, not every step
            self.bar = tqdm(total=total, initial=self.model.num_timesteps, unit="step", disable=not enabled, mininterval=interval)
            self.rewards: deque[float] = deque(maxlen=20)
            self.successes: deque[bool] = deque(maxlen=20)
            self.episodes = 0

        def _on_step(self) -> bool:
            self.bar.update(self.training_env.num_envs)
            for info in self.locals.get("infos", []):
                if "episode" in info:
                    self.episodes += 1
                    self.rewards.append(info["episode"]["r"])
                    self.successes.append(bool(info.get("is_success", False)))
            if self.rewards and self.n_calls % 50 == 0:
                self.bar.set_postfix(
                    refresh=False,
                    episodes=self.episodes,
                    reward=f"{sum(self.rewards) / len(self.rewards):.1f}",
                    success=f"{sum(self.successes) / len(self.successes):.0%}",
                )
            return True

        def _on_training_end(self) -> None:
            self.bar.close()

    return Progress()


def train(args: argparse.Namespace) -> Path:
    """Run (or resume) training; returns the run folder."""
    import torch
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback

    torch.set_num_threads(max(1, args.torch_threads))
    if args.resume is not None:
        run_dir = args.resume
        config_path = run_dir / "config.yaml"
        if not config_path.is_file():
            raise ConfigError(f"--resume {run_dir}: no config.yaml there (not a run folder?)")
        config = yaml.safe_load(config_path.read_text())
        config["total_timesteps"] = args.total_timesteps
        part = len(list(run_dir.glob("part*.monitor.csv"))) + 1
        if (run_dir / "monitor.csv").exists():
            (run_dir / "monitor.csv").rename(run_dir / f"part{part}.monitor.csv")
    else:
        if args.n_envs < 1:
            raise ConfigError(f"--n-envs must be >= 1, got {args.n_envs}")
        config = _config_from_args(args)
        run_dir = _run_dir(args)
        part = 0
    seed = config["seed"] + RESUME_SEED_STRIDE * part
    if not 0 <= seed or seed + config["n_envs"] >= EVAL_SEED_BASE:
        raise ConfigError(f"--seed must be in [0, {EVAL_SEED_BASE - RESUME_SEED_STRIDE * 10}) so test seeds stay unseen")
    run_dir.mkdir(parents=True, exist_ok=True)
    config["versions"] = _versions()
    (run_dir / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))

    venv = _make_vec_env(config, run_dir, seed)
    cls = algorithm_class(config["algo"])
    if args.resume is not None:
        model_path = _latest_model(run_dir)
        model = cls.load(model_path, env=venv, device="cpu", tensorboard_log=str(run_dir / "tb"))
    else:
        model = _new_model(config, venv, run_dir)
    started = time.time()  # wall time includes the pretraining, as the monitor's episode times do
    pretrained = None
    if args.resume is None and config.get("pretrain") is not None:
        from agents.pretrain import pretrain

        pretrained = pretrain(model, config, seed, progress=not args.no_progress, env=_in_process_env(venv))
    remaining = config["total_timesteps"] - model.num_timesteps
    callbacks = CallbackList(
        [
            CheckpointCallback(max(1, config["checkpoint_freq"] // config["n_envs"]), str(run_dir / "checkpoints"), "model"),
            _progress_callback(config["total_timesteps"], enabled=not args.no_progress),
        ]
    )
    interrupted = False
    try:
        if remaining > 0:
            model.learn(remaining, callback=callbacks, reset_num_timesteps=args.resume is None, tb_log_name=config["algo"])
    except KeyboardInterrupt:
        interrupted = True
    finally:
        model.save(run_dir / "model.zip")
        try:
            venv.close()
        except (EOFError, BrokenPipeError, ConnectionResetError):  # workers already gone after Ctrl-C
            pass
    from agents.curves import plot_training_curve

    curve = plot_training_curve(run_dir, title=f"{config['algo'].upper()} on {config['scenario']} ({config['backend']})")
    summary = {
        "timesteps": int(model.num_timesteps),
        "wall_time_s": time.time() - started,
        "interrupted": interrupted,
        **curve,
    }
    if pretrained is not None:
        summary["pretrain"] = pretrained
    history = []
    if (run_dir / "training.json").exists():
        history = json.loads((run_dir / "training.json").read_text()).get("sessions", [])
    (run_dir / "training.json").write_text(json.dumps({**summary, "sessions": [*history, summary]}, indent=2) + "\n")
    state = "interrupted: model saved" if interrupted else "done"
    print(f"{state}: {model.num_timesteps} steps, {curve['episodes']} episodes, run folder {run_dir}/")
    if curve["stable_from_episode"] is not None:
        print(f"reward stable from episode {curve['stable_from_episode']} (curve: {run_dir / 'curve.png'})")
    if interrupted:
        raise KeyboardInterrupt
    return run_dir


def _in_process_env(venv: Any) -> Any:
    """The training env that lives in this process, if any (libsumo allows one simulation per process)."""
    from stable_baselines3.common.vec_env import DummyVecEnv

    from agents.vecenv import HybridVecEnv

    inner = getattr(venv, "venv", venv)  # under VecMonitor
    if isinstance(inner, HybridVecEnv):
        inner = inner.local
    return inner.envs[0] if isinstance(inner, DummyVecEnv) else None


def _latest_model(run_dir: Path) -> Path:
    candidates = [run_dir / "model.zip", *run_dir.glob("checkpoints/model_*_steps.zip")]
    existing = [p for p in candidates if p.exists()]
    if not existing:
        raise ConfigError(f"--resume {run_dir}: no model.zip or checkpoint to continue from")
    return max(existing, key=lambda p: p.stat().st_mtime)


def _interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    # Ctrl-C (and a polite kill) must reach us as KeyboardInterrupt, so the model is saved, even when
    # we were started from a shell that ignores SIGINT for background jobs (nohup, CI)
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, _interrupt)
        signal.signal(signal.SIGTERM, _interrupt)
    try:
        train(args)
    except SumoEnvError as exc:
        print(f"train: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
