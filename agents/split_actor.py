"""A Gaussian actor with one network per action dimension (``policy_kwargs.split_actions``, the project's key).

SB3's ``MlpPolicy`` computes the throttle's and the steering's means from one shared network, so a gradient step on
one dimension (the steering's cloning anchor, :class:`agents.callbacks.Anchor`, or RL's signal on the steering) also
moves the hidden units the other one reads. :class:`SplitActorPolicy` gives each action dimension a network of its
own with the layer sizes of the run's ``net_arch`` (``[64, 64]``: two layers of 64 units per dimension). It is built
as one wider network whose weights between the dimensions' blocks are held at zero (:class:`BlockLinear`: the
weight is multiplied by a fixed 0/1 mask, so those entries get no gradient and stay where they start, at zero): the
action of dimension ``a`` depends only on block ``a``'s weights, and a step on one dimension's loss leaves the
others' weights where they were. The value network is SB3's, unchanged.

Built as plain ``Linear`` and ``Tanh`` layers, the policy keeps the rollout workers' numpy forward
(:class:`agents.fast_policy.FastPolicy`), and a saved model loads with SB3's own ``load``. PPO and TRPO only.
"""

from __future__ import annotations

from typing import Any

import torch
from stable_baselines3.common.policies import ActorCriticPolicy
from torch import nn

__all__ = ["BlockLinear", "SplitActorPolicy", "block_mask"]


def block_mask(blocks: int, rows_per_block: int, cols_per_block: int) -> torch.Tensor:
    """A (blocks x rows, blocks x cols) 0/1 mask, block-diagonal: row block ``a`` reads column block ``a`` only."""
    return torch.block_diag(*[torch.ones(rows_per_block, cols_per_block) for _ in range(blocks)])


class BlockLinear(nn.Linear):
    """A ``Linear`` whose weight acts through a fixed 0/1 mask (its masked entries are zero and get no gradient)."""

    def __init__(self, source: nn.Linear, mask: torch.Tensor):
        super().__init__(source.in_features, source.out_features, bias=source.bias is not None)
        if tuple(mask.shape) != tuple(source.weight.shape):
            raise ValueError(f"BlockLinear: a mask of shape {tuple(mask.shape)} for a weight of {tuple(source.weight.shape)}")
        self.register_buffer("mask", mask.to(source.weight.dtype), persistent=False)
        with torch.no_grad():
            self.weight.copy_(source.weight * self.mask)
            if source.bias is not None:
                self.bias.copy_(source.bias)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return nn.functional.linear(x, self.weight * self.mask, self.bias)


class SplitActorPolicy(ActorCriticPolicy):
    """SB3's Gaussian actor-critic with one actor network per action dimension (module docstring).

    ``net_arch`` is SB3's: a list for both networks or ``dict(pi=..., vf=...)``; the actor's sizes are per action
    dimension, so ``[64, 64]`` builds a ``2 x 64``-wide actor for two actions, block-diagonal after its first layer.
    """

    def __init__(self, observation_space: Any, action_space: Any, lr_schedule: Any, net_arch: Any = None, **kwargs: Any):
        actions = int(action_space.shape[0])
        arch = [64, 64] if net_arch is None else net_arch
        pi, vf = (arch.get("pi", []), arch.get("vf", [])) if isinstance(arch, dict) else (list(arch), list(arch))
        if not pi:
            raise ValueError("SplitActorPolicy needs at least one actor layer (net_arch)")
        self.per_action = [int(n) for n in pi]
        self.actions = actions
        super().__init__(
            observation_space, action_space, lr_schedule, net_arch=dict(pi=[n * actions for n in pi], vf=vf), **kwargs
        )
        # SB3 saves the policy with its constructor parameters (net_arch among them): keep the per-dimension sizes there
        self.net_arch = arch

    def _build(self, lr_schedule: Any) -> None:
        super()._build(lr_schedule)
        n, sizes = self.actions, self.per_action
        layers = list(self.mlp_extractor.policy_net)
        linear = [i for i, m in enumerate(layers) if isinstance(m, nn.Linear)]
        for k, i in enumerate(linear[1:], start=1):  # the first layer reads the whole observation
            layers[i] = BlockLinear(layers[i], block_mask(n, sizes[k], sizes[k - 1]))
        self.mlp_extractor.policy_net = nn.Sequential(*layers)
        self.action_net = BlockLinear(self.action_net, block_mask(n, 1, sizes[-1]))
        # the optimiser SB3 made holds the replaced parameters: make it again over the policy's own
        self.optimizer = self.optimizer_class(self.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs)
