"""Feature extractors for the policies: the social attention of Leurent & Mercat (2019) as an option.

SB3's ``MlpPolicy`` flattens the observation, so every neighbour row has its own weights and the network must learn
the same car in each of the nearest-first slots. :class:`SocialAttention` instead encodes the ego (its row and the
context rows of the extended, conflict and following observations, flattened) and each neighbour row with one shared
encoder, and lets the ego attend to itself and to the present neighbours (multi-head dot-product attention, absent
rows masked): the output does not depend on the order of the neighbour rows, and a car is weighed by what it does,
not by the slot it sits in ("Social Attention for Autonomous Decision-Making in Dense Traffic", Leurent & Mercat,
2019: two heads, 64 units; highway-env's ``EgoAttentionNetwork`` is their code). Its features, the ego's encoding
beside the attention's output, feed the policy's and the value's ``net_arch`` as the flattened observation did.

A run selects it with ``hyperparams.policy_kwargs.features_extractor: social-attention`` (the project's key;
:data:`EXTRACTORS`); ``agents.train`` gives it the number of ego rows of the run's observation.
"""

from __future__ import annotations

from typing import Any

import torch
from gymnasium import spaces
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn

from agents.runconfig import EXTRACTORS

__all__ = ["EXTRACTORS", "SocialAttention", "policy_kwargs"]


class SocialAttention(BaseFeaturesExtractor):
    """The ego's encoding and its attention over itself and the present neighbours: ``2 * embed`` features.

    ``ego_rows``: the observation's rows before the first neighbour row (the ego row and any context rows); a
    neighbour row is present where its first feature (presence) is above 0.5.
    """

    def __init__(self, observation_space: spaces.Box, ego_rows: int, embed: int = 64, heads: int = 2):
        rows, width = observation_space.shape
        if not 1 <= ego_rows < rows:
            raise ValueError(f"SocialAttention needs 1 <= ego_rows < {rows} (the observation's rows), got {ego_rows}")
        super().__init__(observation_space, features_dim=2 * embed)
        self.ego_rows = ego_rows
        self.ego_encoder = nn.Sequential(nn.Linear(ego_rows * width, embed), nn.ReLU(), nn.Linear(embed, embed), nn.ReLU())
        self.other_encoder = nn.Sequential(nn.Linear(width, embed), nn.ReLU(), nn.Linear(embed, embed), nn.ReLU())
        if embed % heads:
            raise ValueError(f"SocialAttention needs embed ({embed}) divisible by heads ({heads})")
        self.heads = heads
        self.query = nn.Linear(embed, embed, bias=False)
        self.key = nn.Linear(embed, embed, bias=False)
        self.value = nn.Linear(embed, embed, bias=False)
        self.output = nn.Linear(embed, embed)

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        ego = self.ego_encoder(observations[:, : self.ego_rows].flatten(1))
        others = observations[:, self.ego_rows :]
        absent = others[..., 0] <= 0.5
        entities = torch.cat([ego[:, None], self.other_encoder(others)], dim=1)  # (batch, 1 + neighbours, embed)
        mask = torch.cat([torch.zeros_like(absent[:, :1]), absent], dim=1)  # the ego itself is always there
        batch, count, embed = entities.shape
        size = embed // self.heads
        # written out rather than torch's fused attention, whose CPU kernel has no second derivative (TRPO's
        # Hessian-vector products need one)
        query = self.query(ego).view(batch, self.heads, 1, size)
        keys = self.key(entities).view(batch, count, self.heads, size).transpose(1, 2)
        values = self.value(entities).view(batch, count, self.heads, size).transpose(1, 2)
        scores = (query @ keys.transpose(-1, -2)) / size**0.5  # (batch, heads, 1, entities)
        scores = scores.masked_fill(mask[:, None, None, :], float("-inf"))
        attended = (torch.softmax(scores, dim=-1) @ values).reshape(batch, embed)
        return torch.cat([ego, self.output(attended)], dim=1)


def policy_kwargs(name: str, ego_rows: int) -> dict[str, Any]:
    """SB3's ``policy_kwargs`` entries for the extractor called ``name`` (one of :data:`EXTRACTORS`)."""
    if name == "flatten":
        return {}
    return {"features_extractor_class": SocialAttention, "features_extractor_kwargs": {"ego_rows": ego_rows}}
