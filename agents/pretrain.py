"""Behaviour-cloning warm start: fit a fresh policy to a scripted driver before RL training.

A run config may hold::

    pretrain:
      controller: lane-follower   # the demonstrator (sumo_env.controllers)
      steps: 20000                # env steps per round
      epochs: 40                  # passes over all data gathered so far, per round
      dagger_rounds: 3            # rounds after the first where the clone drives (DAgger)
      log_std: -1.5               # PPO/TRPO: exploration std after cloning (exp(-1.5) = 0.22)

Round 0 is behaviour cloning: the demonstrator drives the training env (same backend,
scenario and env options, on demonstration seeds of their own: :mod:`agents.seeds`). In each DAgger round (Ross et al.,
2011) the clone drives and the demonstrator labels the states it reaches (a scripted
driver acts from the observation alone, so it can label any state); the data add up and
the clone is refitted. Measured on the SUMO roundabout: plain cloning collides where its
errors take it off the demonstrator's states (creeping into a queue at the yield line).
The actor is fitted to the labels (mean squared error), the critic to the discounted
returns under the training reward, so the first RL updates start from a policy that
reaches its exit and a value function that agrees with it.
PPO and TRPO: mean action and state value of the ActorCriticPolicy, exploration std reset
to ``log_std``. DDPG: actor (and its target) and both Q-networks (and targets) on the
demonstrated (observation, action) pairs.
"""

from __future__ import annotations

import json
import os
import signal
import time
from typing import Any

import numpy as np

from agents import seeds
from agents.runconfig import PretrainConfig, RunConfig
from sumo_env.errors import ConfigError

__all__ = ["PretrainConfig", "collect", "fit", "pretrain"]


def collect(env: Any, controller: Any, steps: int, gamma: float, episode_seed: Any, actor: Any = None) -> dict[str, np.ndarray]:
    """``steps`` steps labelled by ``controller``: observations, its actions, discounted returns-to-go.

    ``actor`` (a model with SB3's ``predict``) drives when given, the controller otherwise:
    DAgger's rounds visit the states the learner reaches and ask the demonstrator what it
    would do there. ``episode_seed(k)`` seeds episode ``k``.
    """
    obs_list, act_list, ret_list = [], [], []
    successes = episodes = 0
    while len(obs_list) < steps:
        obs, _ = env.reset(seed=episode_seed(episodes))
        rewards: list[float] = []
        done = False
        while not done:
            label, _ = controller.predict(obs, deterministic=True)
            act = actor.predict(obs, deterministic=True)[0] if actor is not None else label
            obs_list.append(obs)
            act_list.append(label)
            obs, r, terminated, truncated, info = env.step(np.clip(act, -1.0, 1.0))
            rewards.append(float(r))
            done = terminated or truncated
        g, returns = 0.0, []
        for r in reversed(rewards):
            g = r + gamma * g
            returns.append(g)
        ret_list += returns[::-1]
        episodes += 1
        successes += bool(info.get("is_success", False))
    return {
        "obs": np.asarray(obs_list, dtype=np.float32),
        "actions": np.asarray(act_list, dtype=np.float32),
        "returns": np.asarray(ret_list, dtype=np.float32),
        "episodes": np.asarray(episodes),
        "success_rate": np.asarray(successes / episodes),
    }


def fit(model: Any, demos: dict[str, np.ndarray], cfg: PretrainConfig, seed: int) -> dict[str, float]:
    """Supervised fit of ``model``'s policy (and critic) to ``demos``; returns the final losses."""
    import torch
    from stable_baselines3.common.policies import ActorCriticPolicy

    gen = torch.Generator().manual_seed(seed)
    obs = torch.as_tensor(demos["obs"])
    act = torch.as_tensor(demos["actions"])
    ret = torch.as_tensor(demos["returns"]).unsqueeze(1)
    policy = model.policy
    actor_critic = isinstance(policy, ActorCriticPolicy)
    if not actor_critic and not hasattr(policy, "actor"):
        raise ConfigError(f"pretrain: do not know how to clone into a {type(policy).__name__}")
    opt = torch.optim.Adam(policy.parameters(), lr=cfg.learning_rate)
    scale = float(ret.abs().mean()) or 1.0  # value targets scaled so the two losses weigh alike
    n = len(obs)
    losses = {"actor": float("nan"), "critic": float("nan")}
    policy.set_training_mode(True)
    for _ in range(cfg.epochs):
        perm = torch.randperm(n, generator=gen)
        sums = {"actor": 0.0, "critic": 0.0}
        for i in range(0, n, cfg.batch_size):
            idx = perm[i : i + cfg.batch_size]
            o, a, g = obs[idx], act[idx], ret[idx]
            if actor_critic:
                mean = policy.get_distribution(o).distribution.mean
                actor_loss = torch.nn.functional.mse_loss(mean, a)
                critic_loss = torch.nn.functional.mse_loss(policy.predict_values(o) / scale, g / scale)
            else:
                actor_loss = torch.nn.functional.mse_loss(policy.actor(o), a)
                qs = policy.critic(o, a)
                critic_loss = sum(torch.nn.functional.mse_loss(q / scale, g / scale) for q in qs)
            loss = actor_loss + critic_loss
            opt.zero_grad()
            loss.backward()
            opt.step()
            sums["actor"] += actor_loss.item() * len(idx)
            sums["critic"] += critic_loss.item() * len(idx)
        losses = {k: v / n for k, v in sums.items()}
    policy.set_training_mode(False)
    with torch.no_grad():
        if actor_critic and hasattr(policy, "log_std"):
            policy.log_std.fill_(cfg.log_std)
            if cfg.steering_log_std is not None:
                policy.log_std[-1] = cfg.steering_log_std  # the action's last dimension: the steering
        if not actor_critic:
            policy.actor_target.load_state_dict(policy.actor.state_dict())
            policy.critic_target.load_state_dict(policy.critic.state_dict())
    return losses


def pretrain(model: Any, config: RunConfig, progress: bool = True, env: Any = None) -> dict[str, Any]:
    """Clone the demonstrator of a run ``config`` into ``model`` (BC, then DAgger rounds); a summary for training.json.

    ``env``: a training env of this process to drive (libsumo runs one simulation per
    process, so a process that already holds one must lend it); one is made otherwise.
    """
    from tqdm.auto import tqdm

    from agents.envs import make_env
    from sumo_env.controllers import make_controller

    cfg = config.pretrain or PretrainConfig()
    seed = config.seed
    started = time.time()
    gamma = float(config.hyperparams.get("gamma", 0.99))
    own_env = env is None
    if own_env:
        env = make_env(config.backend, config.scenario_object, config.env)
    rounds = []
    try:
        controller = make_controller(cfg.controller, env)
        data: dict[str, np.ndarray] = {}
        bar = tqdm(total=cfg.dagger_rounds + 1, unit="round", desc=f"cloning {cfg.controller}", disable=not progress)
        for k in range(cfg.dagger_rounds + 1):
            # round 0: the demonstrator drives (behaviour cloning); later rounds: the clone drives, the demonstrator labels
            batch = collect(
                env,
                controller,
                cfg.steps,
                gamma,
                lambda e, k=k: seeds.demonstration_seed(k, seed, e),
                actor=model if k > 0 else None,
            )
            data = {key: np.concatenate([data[key], batch[key]]) if data else batch[key] for key in ("obs", "actions", "returns")}
            losses = fit(model, data, cfg, seed + k)
            driver = cfg.controller if k == 0 else "clone"
            rounds.append(
                {
                    "round": k,
                    "driver": driver,
                    "steps": len(batch["obs"]),
                    "episodes": int(batch["episodes"]),
                    "driver_success_rate": float(batch["success_rate"]),
                    **losses,
                }
            )
            bar.update(1)
            success = f"{float(batch['success_rate']):.0%}"
            bar.set_postfix(refresh=False, driver=driver, success=success, loss=f"{losses['actor']:.4f}")
        bar.close()
    finally:
        if own_env:
            env.close()
    for r in rounds:
        print(
            f"pretrain round {r['round']} ({r['driver']} drives): {r['steps']} steps, {r['episodes']} episodes, "
            f"{r['driver_success_rate']:.0%} success; actor loss {r['actor']:.4f}, critic loss {r['critic']:.4f}"
        )
    summary = {"controller": cfg.controller, "rounds": rounds, "wall_time_s": time.time() - started}
    summary["_demonstrations"] = data  # for the anchor during RL (agents.train drops it from training.json)
    return summary


def pretrain_in_child(model: Any, config: RunConfig, progress: bool = True) -> dict[str, Any]:
    """:func:`pretrain` of ``model`` in a child process with a single-ego env of its own, for a training process
    whose libsumo simulation is taken (libsumo runs one per process: the slot envs of ``train --egos``); the clone's
    parameters come back into ``model``. The same seeds and demonstrations as in-process."""
    import multiprocessing
    import tempfile
    from pathlib import Path

    import torch

    with tempfile.TemporaryDirectory(prefix="sumo-env-pretrain-") as folder:
        tmp = Path(folder)
        model.save(tmp / "start.zip")
        child = multiprocessing.get_context("spawn").Process(
            target=_pretrain_child, args=(config, str(tmp), progress, torch.get_num_threads()), daemon=True
        )
        child.start()
        try:
            child.join()
        finally:
            if child.is_alive():  # interrupted: the warm start does not outlive the run (asked first, then ended)
                os.kill(child.pid, signal.SIGINT)
                child.join(10)
            if child.is_alive():
                child.terminate()
                child.join(5)
        if (tmp / "error.txt").is_file():
            raise ConfigError(f"pretrain: {(tmp / 'error.txt').read_text().strip()}")
        if child.exitcode != 0 or not (tmp / "policy.pt").is_file():
            raise ConfigError(f"pretrain: the warm start's process ended with exit code {child.exitcode} and no clone")
        model.policy.load_state_dict(torch.load(tmp / "policy.pt", weights_only=True))
        summary = json.loads((tmp / "summary.json").read_text())
        with np.load(tmp / "demos.npz") as saved:
            summary["_demonstrations"] = {key: saved[key] for key in saved.files}
    return summary


def _pretrain_child(config: RunConfig, folder: str, progress: bool, threads: int) -> None:
    from pathlib import Path

    import torch

    from agents import algorithms
    from sumo_env.cli import one_line

    tmp = Path(folder)
    torch.set_num_threads(threads)
    try:
        model = algorithms.get(config.algo).sb3_class().load(tmp / "start.zip", device="cpu")
        summary = pretrain(model, config, progress=progress)
        demos = summary.pop("_demonstrations")
        torch.save(model.policy.state_dict(), tmp / "policy.pt")
        np.savez(tmp / "demos.npz", **demos)
        (tmp / "summary.json").write_text(json.dumps(summary))
    except KeyboardInterrupt:
        raise SystemExit(130) from None
    except Exception as exc:  # noqa: BLE001 - every failure goes back to the parent as one line
        (tmp / "error.txt").write_text(one_line(exc, 300))
        raise SystemExit(1) from None
