"""The README's main job: train briefly on the SUMO roundabout (embedded libsumo) and evaluate.

Trains PPO for a few thousand steps, evaluates it on test seeds never seen in training,
evaluates every baseline on the same seeds, and prints the comparison (the headline, then
the paper's Table III). Everything lands in ``runs/demo/``.

    python -m agents.demo [--timesteps 8192] [--episodes 10] [--algo ppo]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from agents import algorithms, compare, evaluate, train


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="demo", description=__doc__.splitlines()[0])
    p.add_argument("--algo", default="ppo", choices=algorithms.names(), help="algorithm (default ppo)")
    p.add_argument("--scenario", default="roundabout", help="scenario (default roundabout)")
    p.add_argument("--timesteps", type=int, default=8192, help="env steps of the short training (default 8192)")
    p.add_argument("--episodes", type=int, default=10, help="test episodes after training (default 10)")
    p.add_argument("--out", type=Path, default=Path("runs/demo"), help="run folder (default runs/demo)")
    args = p.parse_args(argv)
    run = args.out / f"{args.scenario}-sumo-{args.algo}-s0"
    print(f"== training {args.algo.upper()} on SUMO '{args.scenario}' for {args.timesteps} steps (libsumo, embedded)")
    code = train.main(
        [
            "--backend",
            "sumo",
            "--algo",
            args.algo,
            "--scenario",
            args.scenario,
            "--total-timesteps",
            str(args.timesteps),
            "--seed",
            "0",
            "--out",
            str(run),
            "--force",
        ]
    )
    if code:
        return code
    print(f"\n== evaluating on {args.episodes} test episodes (seeds disjoint from training)")
    common = ["--episodes", str(args.episodes), "--seed", "0"]
    code = evaluate.main([str(run), *common])
    if code:
        return code
    print("\n== every baseline on the same test seeds")
    baselines = args.out / "baselines"
    code = evaluate.main(
        ["--baselines", "--scenario", args.scenario, *common, "--out", str(baselines), "--plots", "0", "--no-progress"]
    )
    if code:
        return code
    print("\n== comparison: the headline, then the paper's Table III")
    return compare.main([str(run / "eval"), str(baselines), "--out", str(args.out / "compare")])


if __name__ == "__main__":
    sys.exit(main())
