"""Test metrics of the paper's section IV-B, from the env's per-step ``info``.

Per test episode the recorder keeps the step means of the reward terms that the paper
scores (lane-centering R_LC, efficiency, comfort, energy), the collision and arrival
flags, the return and the length. :func:`aggregate` averages the per-episode means over
episodes (each episode weighs the same) and computes the collision-rate score of eq. 13:

    collision score = 1 - 1000 * collisions / total_steps, clipped to [0, 1]

which is one minus the collisions per thousand steps (ARCHITECTURE.md); collisions per
episode and the success rate (arrived without collision) are reported beside it.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from agents.ahp import INDICATORS, total_score

#: info["rewards"] term -> indicator
STEP_TERMS = {"lane_centering": "lane_centering", "efficient": "efficiency", "comfort": "comfort", "energy": "energy"}


@dataclass
class EpisodeRecord:
    seed: int
    steps: int = 0
    episode_return: float = 0.0
    collided: bool = False
    arrived: bool = False
    success: bool = False
    truncated: bool = False
    time: float = 0.0
    entry: str = ""
    exit: str = ""
    means: dict[str, float] = field(default_factory=dict)
    mean_speed: float = 0.0
    min_ttc: float = math.inf


TRACE_KEYS = ("time", "x", "y", "speed", "speed_limit", "acceleration", "lane_offset", "ttc")


class EpisodeRecorder:
    """Accumulates one episode's steps (and, with ``trace=True``, keeps every step for plots)."""

    def __init__(self, seed: int, reset_info: dict[str, Any], trace: bool = False):
        self.record = EpisodeRecord(seed=seed, entry=str(reset_info.get("entry", "")), exit=str(reset_info.get("exit", "")))
        self._sums = dict.fromkeys(STEP_TERMS.values(), 0.0)
        self._speed = 0.0
        self.trace: dict[str, Any] | None = None
        if trace:
            self.trace = {k: [float(reset_info.get(k, 0.0))] for k in TRACE_KEYS}
            self.trace["rewards"] = {}

    def add(self, reward: float, info: dict[str, Any], terminated: bool, truncated: bool) -> None:
        r = self.record
        r.steps += 1
        r.episode_return += float(reward)
        for term, indicator in STEP_TERMS.items():
            self._sums[indicator] += float(info["rewards"][term])
        self._speed += float(info["speed"])
        r.min_ttc = min(r.min_ttc, float(info["ttc"]))
        r.collided |= bool(info["collided"])
        r.arrived |= bool(info["arrived"])
        r.time = float(info["time"])
        if self.trace is not None:
            for k in TRACE_KEYS:
                self.trace[k].append(float(info[k]))
            for term, value in info["rewards"].items():
                self.trace["rewards"].setdefault(term, [float("nan")]).append(float(value))
        if terminated or truncated:
            r.truncated = bool(truncated)
            r.success = r.arrived and not r.collided

    def finish(self) -> EpisodeRecord:
        r = self.record
        n = max(1, r.steps)
        r.means = {k: v / n for k, v in self._sums.items()}
        r.mean_speed = self._speed / n
        return r


def collision_score(collisions: int, total_steps: int) -> float:
    """Eq. 13, clipped to [0, 1]."""
    if total_steps <= 0:
        return 0.0
    return float(min(1.0, max(0.0, 1.0 - 1000.0 * collisions / total_steps)))


def aggregate(episodes: list[EpisodeRecord], weights: dict[str, float]) -> dict[str, Any]:
    """Table III indicators, total score and plain-reading companions over test episodes."""
    if not episodes:
        raise ValueError("no episodes to aggregate")
    steps = sum(e.steps for e in episodes)
    collisions = sum(e.collided for e in episodes)
    indicators = {"collision": collision_score(collisions, steps)}
    for indicator in STEP_TERMS.values():
        indicators[indicator] = float(np.mean([e.means[indicator] for e in episodes]))
    return {
        "indicators": {k: indicators[k] for k in INDICATORS},
        "total": total_score(indicators, weights),
        "episodes": len(episodes),
        "total_steps": steps,
        "collisions": collisions,
        "collisions_per_episode": collisions / len(episodes),
        "success_rate": float(np.mean([e.success for e in episodes])),
        "arrival_rate": float(np.mean([e.arrived for e in episodes])),
        "mean_return": float(np.mean([e.episode_return for e in episodes])),
        "mean_episode_steps": steps / len(episodes),
        "mean_episode_time": float(np.mean([e.time for e in episodes])),
        "mean_speed": float(np.mean([e.mean_speed for e in episodes])),
    }


def records_as_dicts(episodes: list[EpisodeRecord]) -> list[dict[str, Any]]:
    out = []
    for e in episodes:
        d = asdict(e)
        d["min_ttc"] = None if math.isinf(e.min_ttc) else e.min_ttc
        out.append(d)
    return out


LABELS = {
    "collision": "collision score (eq. 13)",
    "lane_centering": "lane-centering",
    "efficiency": "efficiency",
    "comfort": "comfort",
    "energy": "energy",
}


def markdown_table(result: dict[str, Any], title: str = "") -> str:
    """The evaluate command's table."""
    lines = [f"### {title}", ""] if title else []
    lines += ["| indicator | value | weight |", "|---|---|---|"]
    weights = result["weights"]
    for key in INDICATORS:
        lines.append(f"| {LABELS[key]} | {result['indicators'][key]:.4f} | {weights[key]:.4f} |")
    lines.append(f"| **total (weighted)** | **{result['total']:.4f}** | |")
    lines.append(f"| success rate (arrived, no collision) | {result['success_rate']:.2%} | |")
    lines.append(f"| collisions per episode | {result['collisions_per_episode']:.3f} ({result['collisions']} in total) | |")
    lines.append(f"| mean episode return | {result['mean_return']:.2f} | |")
    lines.append(f"| mean episode length | {result['mean_episode_steps']:.1f} steps, {result['mean_episode_time']:.1f} s | |")
    lines.append(f"| episodes / total steps | {result['episodes']} / {result['total_steps']} | |")
    return "\n".join(lines) + "\n"
