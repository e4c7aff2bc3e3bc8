"""The policy's copy a rollout worker samples with, and the rollout recorder.

:class:`FastPolicy` is an SB3 ``ActorCriticPolicy``'s sampling forward in numpy (a torch
forward per env step costs several times what the small MLPs of this task compute);
:func:`rollout` runs one env for a rollout with it and records every step in the layout
:mod:`agents.vecenv` replays into SB3's own collection loop.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np


def _step_and_reset(env: gym.Env, action: np.ndarray) -> tuple[np.ndarray, float, bool, dict, dict]:
    """One step with SubprocVecEnv's auto-reset: (obs, reward, done, info, reset_info)."""
    obs, reward, terminated, truncated, info = env.step(action)
    done = terminated or truncated
    info["TimeLimit.truncated"] = truncated and not terminated
    reset_info: dict[str, Any] = {}  # read by the training process on done steps only
    if done:
        info["terminal_observation"] = obs
        obs, reset_info = env.reset()
    return obs, float(reward), done, info, reset_info


class FastPolicy:
    """An SB3 ActorCriticPolicy's sampling forward (MLP, diagonal Gaussian) in numpy.

    For the small MLPs of this task a torch forward per env step costs several times what the
    env step does (tensor creation, autograd bookkeeping, dispatch); the same arithmetic in
    numpy on float32 arrays is about ten times faster, and gives the same mean, value and
    log-probability to float32 rounding (tested against SB3's own collection, and against
    ``evaluate_actions`` on the actions it sampled: values and log-probabilities). Noise comes
    from a numpy generator seeded from the algorithm's torch stream, so a seed still fixes
    every rollout. Policies of another shape fall back to torch (:func:`rollout`).
    """

    def __init__(self, policy: Any, seed: int):
        import torch as th

        def weight(m: Any) -> Any:  # a block-diagonal layer (agents.split_actor.BlockLinear) acts through its mask
            w = m.weight.detach()
            return w * m.mask if getattr(m, "mask", None) is not None else w

        def layers(module: Any) -> list[tuple[np.ndarray, np.ndarray] | str]:
            out: list[tuple[np.ndarray, np.ndarray] | str] = []
            for m in module:
                if isinstance(m, th.nn.Linear):
                    out.append((weight(m).cpu().numpy().T.copy(), m.bias.detach().cpu().numpy().copy()))
                else:
                    out.append(type(m).__name__)
            return out

        self.pi = layers(policy.mlp_extractor.policy_net)
        self.vf = layers(policy.mlp_extractor.value_net)
        self.action = (weight(policy.action_net).numpy().T.copy(), policy.action_net.bias.detach().numpy().copy())
        self.value = (policy.value_net.weight.detach().numpy().T.copy(), policy.value_net.bias.detach().numpy().copy())
        self.log_std = policy.log_std.detach().numpy().astype(np.float32).copy()
        self.std = np.exp(self.log_std)
        self.log_norm = float(np.sum(self.log_std) + 0.5 * len(self.log_std) * np.log(2 * np.pi))
        self.rng = np.random.default_rng(seed)

    @staticmethod
    def supports(policy: Any) -> bool:
        import torch as th
        from stable_baselines3.common.distributions import DiagGaussianDistribution
        from stable_baselines3.common.torch_layers import FlattenExtractor

        extractor = getattr(policy, "mlp_extractor", None)
        nets = (getattr(extractor, "policy_net", None), getattr(extractor, "value_net", None))
        simple = all(
            isinstance(n, th.nn.Sequential) and all(isinstance(m, th.nn.Linear | th.nn.Tanh | th.nn.ReLU) for m in n)
            for n in nets
        )
        gaussian = isinstance(policy.action_dist, DiagGaussianDistribution)
        return (
            simple
            and gaussian
            and isinstance(getattr(policy, "features_extractor", None), FlattenExtractor)
            and getattr(policy, "share_features_extractor", False)
            and not policy.use_sde
            and not policy.squash_output
        )

    @staticmethod
    def _forward(x: np.ndarray, layers: list) -> np.ndarray:
        for layer in layers:
            if layer == "Tanh":
                x = np.tanh(x)
            elif layer == "ReLU":
                x = np.maximum(x, 0.0)
            else:
                x = x @ layer[0] + layer[1]
        return x

    def batch(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(actions, values, log-probabilities) sampled for a batch of observations, one forward for all."""
        x = np.asarray(obs, dtype=np.float32).reshape(len(obs), -1)
        mean = self._forward(self._forward(x, self.pi), [self.action])
        values = self._forward(self._forward(x, self.vf), [self.value])[:, 0]
        noise = self.rng.standard_normal(mean.shape).astype(np.float32)
        actions = mean + self.std * noise
        log_probs = -0.5 * np.sum(noise * noise, axis=1) - self.log_norm
        return actions.astype(np.float32), values, log_probs

    def __call__(self, obs: np.ndarray) -> tuple[np.ndarray, float, float]:
        x = np.asarray(obs, dtype=np.float32).reshape(-1)
        mean = self._forward(self._forward(x, self.pi), [self.action])
        value = float(self._forward(self._forward(x, self.vf), [self.value])[0])
        noise = self.rng.standard_normal(mean.shape).astype(np.float32)
        action = mean + self.std * noise
        log_prob = float(-0.5 * np.sum(noise * noise) - self.log_norm)
        return action.astype(np.float32), value, log_prob


def rollout(
    env: gym.Env, policy: Any, obs: np.ndarray, n_steps: int, abort: Any = None, seed: int | None = None
) -> tuple[dict[str, Any], np.ndarray]:
    """``n_steps`` of ``policy`` (an SB3 ActorCriticPolicy) on one env from ``obs``, recorded as
    SB3's OnPolicyAlgorithm.collect_rollouts would see them; returns (record, last obs).

    Actions are sampled (by :class:`FastPolicy` with ``seed`` where the policy allows it, else
    by the policy itself on torch's stream) and clipped (or unscaled) as collect_rollouts does;
    ``abort`` (a shared flag) ends the rollout early when the training process closes the env.
    """
    import torch as th
    from stable_baselines3.common.utils import obs_as_tensor

    low, high = env.action_space.low, env.action_space.high
    rec: dict[str, list] = {
        key: [] for key in ("obs", "rewards", "dones", "infos", "reset_infos", "actions", "values", "log_probs")
    }
    rec["start_obs"] = obs
    policy.set_training_mode(False)
    fast = FastPolicy(policy, seed) if seed is not None and FastPolicy.supports(policy) else None
    for _ in range(n_steps):
        if abort is not None and abort.value:
            break
        if fast is not None:
            action, value, log_prob = fast(obs)
        else:
            with th.no_grad():
                actions, values, log_probs = policy(obs_as_tensor(obs[None], policy.device))
            action, value, log_prob = actions.cpu().numpy()[0], float(values[0, 0]), float(log_probs[0])
        clipped = policy.unscale_action(action) if policy.squash_output else np.clip(action, low, high)
        rec["actions"].append(action)
        rec["values"].append(value)
        rec["log_probs"].append(log_prob)
        obs, reward, done, info, reset_info = _step_and_reset(env, clipped)
        for key, value in (("obs", obs), ("rewards", reward), ("dones", done), ("infos", info), ("reset_infos", reset_info)):
            rec[key].append(value)
    return rec, obs
