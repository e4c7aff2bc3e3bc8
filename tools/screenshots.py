"""Images for the README: a rendered frame on each backend and a trajectory plot.

Usage::

    python -m tools.screenshots --out docs/images
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

import gymnasium as gym
from PIL import Image

import sumo_env
from agents import evaluate
from sumo_env.controllers import LaneFollower

ROOT = Path(__file__).resolve().parents[1]


def frame(backend: str, scenario: str, steps: int, out: Path) -> None:
    env = gym.make(sumo_env.ENV_ID, backend=backend, scenario=scenario, render_mode="rgb_array", render_size=480)
    policy = LaneFollower(env.unwrapped.config)
    obs, _ = env.reset(seed=1)
    for _ in range(steps):
        action, _ = policy.predict(obs)
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    Image.fromarray(env.render()).save(out)
    env.close()


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.screenshots", description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=ROOT / "docs" / "images", help="folder for the images (default docs/images)")
    p.add_argument("--scenario", default="roundabout", help="scenario to draw (default roundabout)")
    p.add_argument("--steps", type=int, default=30, help="env steps before the picture (default 30)")
    args = p.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    frame("sumo", args.scenario, args.steps, args.out / "frame-sumo.png")
    highway_scenario = args.scenario if args.scenario in ("roundabout", "roundabout2") else "roundabout"
    frame("highway", highway_scenario, args.steps, args.out / "frame-highway.png")
    with tempfile.TemporaryDirectory() as tmp:
        code = evaluate.main(
            [
                "--controller",
                "lane-follower",
                "--scenario",
                args.scenario,
                "--episodes",
                "1",
                "--plots",
                "1",
                "--out",
                tmp,
                "--no-progress",
            ]
        )
        if code:
            return code
        shutil.copy(Path(tmp) / "media" / "episode0-trajectory.png", args.out / "trajectory.png")
        shutil.copy(Path(tmp) / "media" / "episode0-series.png", args.out / "series.png")
    print(f"written: {', '.join(str(p) for p in sorted(args.out.iterdir()))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
