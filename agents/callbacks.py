"""The training run's callbacks, as SB3 ``BaseCallback`` classes (agents.train puts them together, in this order):

* :class:`ActorFreeze`: PIRLNav's critic warm-up after an imitation warm start;
* :class:`Anchor`: the cloning anchor towards the warm start's demonstrations (optionally decaying, DAPG);
* :class:`MultiplierUpdate`: the Lagrange multiplier's step after every rollout (:mod:`agents.lagrangian`);
* :class:`Validation`: the policy on validation episodes, the best model kept in ``best/``;
* :class:`Checkpoint`: ``checkpoints/model_<steps>_steps.zip``, written atomically;
* :class:`Progress`: the tqdm bar.
"""

from __future__ import annotations

import json
import sys
import warnings
from collections import deque
from pathlib import Path
from typing import Any

import numpy as np
import torch
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.policies import ActorCriticPolicy

from agents import lagrangian, seeds
from agents.atomic import save_model, write_text
from agents.lagrangian import HISTORY_FILE
from agents.runconfig import PretrainConfig, RunConfig


def rollout_size(model: Any) -> int:
    """Env steps of one rollout of ``model`` (PPO/TRPO: n_steps in every env; DDPG: its train frequency)."""
    per_env = getattr(model, "n_steps", None) or getattr(getattr(model, "train_freq", None), "frequency", 1)
    return max(1, int(per_env) * int(model.n_envs))


def actor_parameters(policy: Any) -> dict[str, Any]:
    """The actor's parameters of an SB3 ActorCriticPolicy, by name: everything but the value branch
    (``mlp_extractor.value_net``, ``value_net``, a separate ``vf_features_extractor``)."""
    critic = ("mlp_extractor.value_net.", "value_net.", "vf_features_extractor.")
    return {name: p for name, p in policy.named_parameters() if not name.startswith(critic)}


class ActorFreeze(BaseCallback):
    """PIRLNav's critic warm-up (Ramrakhya et al., 2023): for the first ``rollouts`` RL rollouts of the run, the
    actor's parameters are put back after each update (only the critic learns), so that the policy's first steps
    follow a critic fitted to the RL return. A shared feature extractor counts as the actor's (put back); the
    default MLP policy has none with parameters. Counted from the run's start: a resumed run goes on."""

    def __init__(self, rollouts: int):
        super().__init__()
        self.rollouts = rollouts
        self.saved: dict[str, Any] | None = None

    def _init_callback(self) -> None:
        self.done = self.model.num_timesteps // rollout_size(self.model)

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:  # the update comes next: keep the actor as it is now
        self.saved = None
        if self.done < self.rollouts:
            self.saved = {k: p.detach().clone() for k, p in actor_parameters(self.model.policy).items()}
        self.done += 1
        self.logger.record("pretrain/actor_frozen", float(self.saved is not None))

    def _on_rollout_start(self) -> None:  # the update is over: put the actor back
        if self.saved is not None:
            with torch.no_grad():
                for k, p in actor_parameters(self.model.policy).items():
                    p.copy_(self.saved[k])
            self.saved = None

    def _on_training_end(self) -> None:
        self._on_rollout_start()


class Anchor(BaseCallback):
    """After every rollout, ``cfg.anchor_steps`` minibatches of behaviour cloning on the demonstrations at
    ``cfg.anchor_weight`` times the RL learning rate, that weight multiplied by ``cfg.anchor_decay`` after each rollout
    (counted from the run's start, so a resumed run goes on where it stopped): the actor's mean is pulled towards the
    demonstrator's actions where RL does not push it elsewhere. With ``cfg.steering_anchor_decay`` set apart from it,
    the throttle (action 0) and the steering (action 1) are cloned in two steps per minibatch, each by its own
    optimizer at its own decayed rate."""

    def __init__(self, demos: dict[str, np.ndarray], cfg: PretrainConfig, seed: int):
        super().__init__()
        self.obs = torch.as_tensor(demos["obs"])
        self.act = torch.as_tensor(demos["actions"])
        self.cfg = cfg
        self.gen = torch.Generator().manual_seed(seed)
        split = cfg.steering_anchor_decay is not None and cfg.steering_anchor_decay != cfg.anchor_decay
        #: Per optimizer: the action dimensions it clones (None: all) and its decay per rollout.
        self.groups: list[tuple[slice | None, float]] = (
            [(slice(0, 1), cfg.anchor_decay), (slice(1, 2), float(cfg.steering_anchor_decay))]
            if split
            else [(None, cfg.anchor_decay)]
        )

    def _init_callback(self) -> None:
        self.base_lr = self.cfg.anchor_weight * self.model.lr_schedule(1.0)
        self.optimizers = [torch.optim.Adam(self.model.policy.parameters(), lr=self.base_lr) for _ in self.groups]
        self.done = self.model.num_timesteps // rollout_size(self.model)

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        rates = [self.base_lr * decay**self.done for _, decay in self.groups]
        self.done += 1
        self.logger.record("pretrain/anchor_lr", rates[0])
        if len(rates) > 1:
            self.logger.record("pretrain/steering_anchor_lr", rates[1])
        live = [i for i, lr in enumerate(rates) if lr >= 1e-3 * self.base_lr]  # decayed to nothing: spare the steps
        if not live:
            return
        for i in live:
            for group in self.optimizers[i].param_groups:
                group["lr"] = rates[i]
        policy = self.model.policy
        policy.set_training_mode(True)
        for _ in range(self.cfg.anchor_steps):
            idx = torch.randint(len(self.obs), (self.cfg.batch_size,), generator=self.gen)
            for i in live:
                dims = self.groups[i][0]
                if isinstance(policy, ActorCriticPolicy):
                    mean = policy.get_distribution(self.obs[idx]).distribution.mean
                else:
                    mean = policy.actor(self.obs[idx])
                target = self.act[idx]
                if dims is not None:
                    mean, target = mean[:, dims], target[:, dims]
                loss = torch.nn.functional.mse_loss(mean, target)
                self.optimizers[i].zero_grad()
                loss.backward()
                self.optimizers[i].step()
        policy.set_training_mode(False)


class MultiplierUpdate(BaseCallback):
    """After each rollout: the multiplier's gradient step from the rollout's episode costs, sent to every env
    (:mod:`agents.lagrangian`); ``lagrangian.json`` in ``run_dir`` keeps its history."""

    def __init__(self, run_dir: Path, rule: lagrangian.Multiplier):
        super().__init__()
        self.run_dir = run_dir
        self.rule = rule  # the update and its state; rule.value: the multiplier now

    def _init_callback(self) -> None:
        self.every = lagrangian.OFF_POLICY_UPDATE_STEPS if isinstance(self.model, OffPolicyAlgorithm) else 0
        self.last_update = self.model.num_timesteps
        self.running = np.zeros(self.training_env.num_envs)
        self.finished: list[float] = []
        self.arrived: list[bool] = []
        path = self.run_dir / HISTORY_FILE
        self.history = json.loads(path.read_text()).get("history", []) if path.is_file() else []
        self.training_env.set_attr("multiplier", self.rule.value)
        if self.rule.config.min_success > 0:
            self.training_env.set_attr("success_multiplier", self.rule.success)

    def _on_step(self) -> bool:
        for i, (info, done) in enumerate(zip(self.locals["infos"], self.locals["dones"], strict=True)):
            self.running[i] += float(info.get("cost", 0.0))
            if done:
                self.finished.append(float(self.running[i]))
                self.arrived.append(bool(info.get("is_success", False)))
                self.running[i] = 0.0
        return True

    def _on_rollout_end(self) -> None:
        if not self.finished or self.num_timesteps - self.last_update < self.every:
            return
        self.last_update = self.num_timesteps
        cost, arrived = float(np.mean(self.finished)), float(np.mean(self.arrived))
        multiplier = self.rule.update(cost, arrived)
        self.training_env.set_attr("multiplier", multiplier)
        self.logger.record("lagrangian/multiplier", multiplier)
        self.logger.record("lagrangian/episode_cost", cost)
        row = {"steps": int(self.num_timesteps), "episode_cost": cost, "episodes": len(self.finished)}
        if self.rule.config.min_success > 0:
            self.training_env.set_attr("success_multiplier", self.rule.success)
            self.logger.record("lagrangian/success_multiplier", self.rule.success)
            row.update(success_rate=arrived, success_multiplier=self.rule.success)
        self.history.append({**row, "multiplier": multiplier})
        self.finished, self.arrived = [], []
        data = {"multiplier": multiplier, "pid": self.rule.state(), "history": self.history}
        write_text(self.run_dir / HISTORY_FILE, json.dumps(data) + "\n")


class Validation(BaseCallback):
    """Every ``every_calls`` steps, the policy on ``config.eval_episodes`` validation episodes (their own seeds:
    agents.seeds), its driving score logged (TensorBoard ``validation/``, ``validation.json``) and the best model
    kept as a run folder ``best/`` (``evaluate RUN/best``). The evaluation env lives in this process: on SUMO it
    runs through traci beside the training env's libsumo (sumo_interface="auto")."""

    def __init__(self, config: RunConfig, run_dir: Path, every_calls: int):
        super().__init__()
        self.config = config
        self.run_dir = run_dir
        self.every_calls = every_calls

    def _init_callback(self) -> None:
        from agents.envs import make_env

        config = self.config
        with warnings.catch_warnings():  # the traci beside the training env's libsumo is meant here
            warnings.filterwarnings("ignore", message=".*runs SUMO through traci")
            self.env = make_env(config.backend, config.scenario_object, config.env, safety_layer=config.safety_layer)
            self.env.reset(seed=seeds.validation_seed(config.seed, 0))
        path = self.run_dir / "validation.json"  # a resumed run goes on with its history and keeps its best model
        self.history: list[dict[str, Any]] = json.loads(path.read_text())["history"] if path.is_file() else []
        self.best = max((r["driving_score"] for r in self.history), default=-1.0)

    def _on_step(self) -> bool:
        if self.n_calls % self.every_calls == 0:
            self.validate()
        return True

    def validate(self) -> None:
        from agents.evaluate import run_episodes
        from agents.metrics import headline

        config, run_dir = self.config, self.run_dir
        records, _samples, _media = run_episodes(
            self.env,
            self.model,
            lambda k: seeds.validation_seed(config.seed, k),
            config.eval_episodes,
            deterministic=True,
            progress=False,
        )
        scores = headline(records)
        success = sum(r.success for r in records) / len(records)
        row = {
            "steps": int(self.num_timesteps),
            "driving_score": scores["driving_score"],
            "success_rate": success,
            "seeds": [r.seed for r in records],
        }
        self.history.append(row)
        self.logger.record("validation/driving_score", scores["driving_score"])
        self.logger.record("validation/success_rate", success)
        if scores["driving_score"] > self.best:
            self.best = scores["driving_score"]
            save_model(self.model, run_dir / "best" / "model.zip")
            write_text(run_dir / "best" / "config.yaml", (run_dir / "config.yaml").read_text())
        best = max(self.history, key=lambda r: r["driving_score"])
        write_text(run_dir / "validation.json", json.dumps({"best": best, "history": self.history}, indent=2) + "\n")

    def _on_training_end(self) -> None:
        self.env.close()


class Checkpoint(BaseCallback):
    """``model_<steps>_steps.zip`` in ``folder`` every ``every_calls`` vector steps, written atomically."""

    def __init__(self, every_calls: int, folder: Path):
        super().__init__()
        self.every_calls = every_calls
        self.folder = folder

    def _on_step(self) -> bool:
        if self.n_calls % self.every_calls == 0:
            save_model(self.model, self.folder / f"model_{self.num_timesteps}_steps.zip")
        return True


class Progress(BaseCallback):
    """tqdm bar up to ``total`` steps: steps, episodes, mean reward and success rate of the last 20 episodes."""

    def __init__(self, total: int, enabled: bool):
        super().__init__()
        self.total = total
        self.enabled = enabled

    def _on_training_start(self) -> None:
        from tqdm.auto import tqdm

        interval = 0.5 if sys.stderr.isatty() else 10.0  # a log file gets a line every 10 s, not every step
        self.bar = tqdm(
            total=self.total, initial=self.model.num_timesteps, unit="step", disable=not self.enabled, mininterval=interval
        )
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
