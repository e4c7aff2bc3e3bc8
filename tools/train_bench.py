"""Training benchmark: PPO and TRPO on the SUMO one-lane roundabout, then the paper's evaluation.

Trains each algorithm (concurrently, one process each), evaluates every model on 50 test
episodes, and writes ``<out>/train_bench.md`` with, per algorithm: steps, episodes and
wall-clock time to a stable reward (the stabilisation episode of agents.curves), total
wall time, and the Table III comparison (plus the scripted lane follower for reference).

Usage::

    python tools/train_bench.py --timesteps 150000 --out runs/train_bench
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from agents import compare, evaluate  # noqa: E402
from agents.curves import monitor_files  # noqa: E402


def _episode_times(run: Path) -> list[float]:
    times: list[float] = []
    for path in monitor_files(run):
        with path.open() as f:
            rows = [line for line in f if not line.startswith("#")]
        times += [float(r["t"]) for r in csv.DictReader(rows)]
    return times


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--algos", nargs="+", default=["ppo", "trpo"])
    p.add_argument("--scenario", default="roundabout")
    p.add_argument("--timesteps", type=int, default=150_000)
    p.add_argument("--episodes", type=int, default=50)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, default=Path("runs/train_bench"))
    p.add_argument("--config", type=Path, help="a train --config file for every run (hyperparams/env overrides)")
    p.add_argument("--skip-training", action="store_true", help="only evaluate and report existing runs")
    args = p.parse_args(argv)
    runs = {a: args.out / f"{args.scenario}-sumo-{a}-s{args.seed}" for a in args.algos}
    if not args.skip_training:
        procs = []
        for algo, run in runs.items():
            cmd = [sys.executable, "-m", "agents.train", "--backend", "sumo", "--algo", algo, "--scenario", args.scenario,
                   "--total-timesteps", str(args.timesteps), "--seed", str(args.seed), "--out", str(run)]  # fmt: skip
            if args.config is not None:
                cmd += ["--config", str(args.config.resolve())]
            args.out.mkdir(parents=True, exist_ok=True)
            log = (args.out / f"{algo}.log").open("w")
            procs.append((algo, subprocess.Popen(cmd, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)))
            print(f"training {algo}: log {args.out / f'{algo}.log'}")
        for algo, proc in procs:
            if proc.wait() != 0:
                print(f"training {algo} failed (exit {proc.returncode})", file=sys.stderr)
                return 1
    lines = [
        "| algorithm | steps | episodes | stable from episode | wall time to stable | total wall time |",
        "|---|---|---|---|---|---|",
    ]
    for algo, run in runs.items():
        summary = json.loads((run / "training.json").read_text())
        stable = summary["stable_from_episode"]
        times = _episode_times(run)
        to_stable = f"{times[stable - 1] / 60:.1f} min" if stable and stable <= len(times) else "not stable"
        lines.append(f"| {algo.upper()} | {summary['timesteps']} | {summary['episodes']} | {stable or '-'} | {to_stable} | "
                     f"{summary['wall_time_s'] / 60:.1f} min |")  # fmt: skip
        evaluate.main([str(run), "--episodes", str(args.episodes), "--seed", "0", "--no-progress"])
    baseline = args.out / "lane-follower"
    evaluate.main(["--controller", "lane-follower", "--scenario", args.scenario, "--episodes", str(args.episodes), "--seed", "0",
                   "--out", str(baseline), "--no-progress"])  # fmt: skip
    compare.main([*(str(r / "eval") for r in runs.values()), str(baseline), "--out", str(args.out / "compare")])
    report = "\n".join(lines) + "\n\n" + (args.out / "compare" / "compare.md").read_text()
    (args.out / "train_bench.md").write_text(report)
    print(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
