"""Tune the lane follower's one parameter, its cruising speed, on validation episodes (never test ones).

Evaluates ``LaneFollower(target_speed=v)`` for each ``--speeds`` value on ``--episodes``
validation episodes and prints success, collisions, efficiency, the driving score and the
paper's Table III total; the best speed by driving score is what ``lane-follower-tuned``
(:data:`sumo_env.controllers.TUNED_SPEED`) should be.

Usage::

    python -m tools.tune_lane_follower --scenario roundabout --speeds 6 7 8 9 10 11 12 --episodes 100
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from agents import seeds
from agents.ahp import PAPER_WEIGHTS
from agents.envs import make_env
from agents.evaluate import run_episodes
from agents.metrics import aggregate
from sumo_env.controllers import LaneFollower


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.tune_lane_follower", description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="roundabout", help="scenario (default roundabout)")
    p.add_argument("--backend", default="sumo", help="simulator (default sumo)")
    p.add_argument("--speeds", type=float, nargs="+", default=[6, 7, 8, 9, 10, 11, 12], help="target speeds, m/s (default 6-12)")
    p.add_argument("--episodes", type=int, default=100, help="validation episodes per speed (default 100)")
    args = p.parse_args(argv)
    env = make_env(args.backend, args.scenario)
    lines = [
        "| target speed (m/s) | success | collisions | efficiency | driving score | Table III total |",
        "|---|---|---|---|---|---|",
    ]
    best = None
    try:
        for speed in args.speeds:
            policy = LaneFollower(env.unwrapped.config, target_speed=speed)
            episodes, _samples, _media = run_episodes(
                env,
                policy,
                lambda k: seeds.validation_seed(0, k),
                args.episodes,
                deterministic=True,
                progress=False,
                out=Path("."),
            )
            r = aggregate(episodes, PAPER_WEIGHTS)
            lines.append(
                f"| {speed:g} | {r['success_rate']:.0%} | {r['collisions']} | {r['indicators']['efficiency']:.3f} | "
                f"{r['driving_score']:.4f} | {r['total']:.4f} |"
            )
            print(lines[-1], flush=True)
            if best is None or r["driving_score"] > best[1]:
                best = (speed, r["driving_score"])
    finally:
        env.close()
    print("\n".join(lines))
    print(f"best: {best[0]:g} m/s (driving score {best[1]:.4f}) on {args.episodes} validation episodes of {args.scenario}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
