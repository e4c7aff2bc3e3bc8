"""Training on the driving score itself: a reward whose return is the episode's driving score.

``objective: driving-score`` in a run config replaces the env's reward (the paper's eq. 12 and
its shaping) by a Markov reward whose return tracks the episode's driving score
(:mod:`agents.scores`: route completion x the time-mean step quality), per step::

    r = (share of the route driven in the step) - (1 - quality of the step) / REFERENCE_STEPS

with the quality :func:`agents.scores.step_quality`, the weighted average the driving score takes.
The progress terms sum to the route completion; every step then costs what it loses against a
perfect one, scaled to an episode of :data:`REFERENCE_STEPS` steps, so waiting costs (a
standing car's quality is about 0.64) as it lowers the score's time mean, and a standstill's
return is negative. An at-fault collision, and leaving the road, cost ``collision_cost`` (the
score's multipliers zero such an episode); the score's other infractions cost what their multipliers take
from a whole episode's worth: a collision the ego did not cause ``1 - 0.60``, a right-of-way
violation ``1 - 0`` (:data:`agents.scores.INFRACTION_PENALTIES`), so training follows the
same fault and infraction rules as the evaluation. The env's own reward stays in
``info["rewards"]``, so evaluation scores every model alike.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from agents import scores

OBJECTIVES = ("env", "driving-score")
#: What an at-fault collision costs under the driving-score objective (a whole episode's worth).
COLLISION_COST = 1.0
#: Control steps of an episode the step losses are scaled to: about a roundabout crossing at the limits.
REFERENCE_STEPS = 60.0


class DrivingScoreReward(gym.Wrapper):
    """The env with the driving-score objective as its reward (module docstring)."""

    def __init__(self, env: gym.Env, collision_cost: float = COLLISION_COST):
        super().__init__(env)
        self.collision_cost = collision_cost
        self._share = 0.0

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        self._share = _share(info)
        return obs, info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, _reward, terminated, truncated, info = self.env.step(action)
        share = 1.0 if info["is_success"] else _share(info)
        quality = scores.step_quality(info["rewards"], float(info["ttc"]))
        reward = max(0.0, share - self._share) - (1.0 - quality) / REFERENCE_STEPS
        # the score zeroes an episode with an at-fault collision or off the road (once, whatever else happened)
        if info.get("off_road", False) or (info["collided"] and info.get("collision_at_fault", True)):
            reward -= self.collision_cost
        elif info["collided"]:
            reward -= 1.0 - scores.INFRACTION_PENALTIES["collision_not_at_fault"]
        if info.get("right_of_way_violation", False):
            reward -= 1.0 - scores.INFRACTION_PENALTIES["right_of_way_violation"]
        self._share = share
        return obs, float(reward), terminated, truncated, info


def _share(info: dict[str, Any]) -> float:
    return scores.route_completion(float(info.get("progress", 0.0)), float(info.get("route_length", 0.0)))
