"""Simulator fidelity figures (docs/backends.md): TTC before collisions, the lane follower on both backends,
collisions among human drivers.

* ``ttc``: the lane follower at 14 m/s on SUMO's roundabout (it collides); for every collision, the TTC
  the env reported on the step before (a TTC without blind spots reads under 1.5 s there).
* ``lane-follower``: the shipped lane follower (7 m/s) on both backends' roundabout: success, collisions
  at fault / not at fault (a rear-ended ego is not at fault).
* ``humans``: simulated seconds of human traffic alone (no ego) on both backends, and how many human
  drivers crashed.

Usage::

    python -m tools.fidelity --episodes 100 --seconds 3600
"""

from __future__ import annotations

import argparse
import math
import sys
import time

from agents import seeds
from agents.envs import make_env
from sumo_env.backends import make_backend
from sumo_env.config import EnvConfig
from sumo_env.controllers import LaneFollower


def ttc_before_collisions(episodes: int, speed: float = 14.0) -> dict:
    env = make_env("sumo", "roundabout")
    policy = LaneFollower(env.unwrapped.config, target_speed=speed)
    before = []
    try:
        for k in range(episodes):
            obs, _ = env.reset(seed=seeds.test_seed(0, k))
            previous = math.inf
            while True:
                obs, _, terminated, truncated, info = env.step(policy.predict(obs)[0])
                if info["collided"]:
                    before.append(previous)
                if terminated or truncated:
                    break
                previous = info["ttc"]
    finally:
        env.close()
    return {"episodes": episodes, "collisions": len(before), "ttc_before": before, "below_1_5_s": sum(t < 1.5 for t in before)}


def lane_follower(backend: str, episodes: int) -> dict:
    env = make_env(backend, "roundabout")
    policy = LaneFollower(env.unwrapped.config)
    success = at_fault = not_at_fault = 0
    try:
        for k in range(episodes):
            obs, _ = env.reset(seed=seeds.test_seed(0, k))
            while True:
                obs, _, terminated, truncated, info = env.step(policy.predict(obs)[0])
                if terminated or truncated:
                    break
            success += info["is_success"]
            if info["collided"]:
                at_fault += bool(info["collision_at_fault"])
                not_at_fault += not info["collision_at_fault"]
    finally:
        env.close()
    return {"episodes": episodes, "success": success, "at_fault": at_fault, "not_at_fault": not_at_fault}


def humans(backend: str, seconds: float) -> dict:
    config = EnvConfig(backend=backend, scenario="roundabout")
    sim = make_backend(config, config.scenario)
    started = time.time()
    try:
        sim.restart(1)
        sim.simulate(seconds)
        return {"seconds": seconds, "crashed_humans": sim.crashed_humans, "wall_s": time.time() - started}
    finally:
        sim.close()


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.fidelity", description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=100, help="test episodes per backend (default 100)")
    p.add_argument("--seconds", type=float, default=3600.0, help="seconds of traffic without an ego (default 3600)")
    args = p.parse_args(argv)
    t = ttc_before_collisions(args.episodes)
    before = [round(x, 2) for x in t["ttc_before"]]
    print(
        f"SUMO, lane follower at 14 m/s, {t['episodes']} test episodes: {t['collisions']} collisions, "
        f"{t['below_1_5_s']} preceded by TTC < 1.5 s; TTC the step before: {before}"
    )
    for backend in ("sumo", "highway"):
        r = lane_follower(backend, args.episodes)
        print(
            f"{backend}: lane follower (7 m/s), {r['episodes']} test episodes: {r['success']} successes, "
            f"collisions at fault / not at fault: {r['at_fault']} / {r['not_at_fault']}",
            flush=True,
        )
    for backend in ("sumo", "highway"):
        h = humans(backend, args.seconds)
        print(
            f"{backend}: {h['seconds']:g} s of human traffic alone: {h['crashed_humans']} human drivers crashed "
            f"({h['wall_s']:.0f} s wall)",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
