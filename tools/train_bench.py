"""Training benchmark: PPO and TRPO on the SUMO one-lane roundabout, then the paper's evaluation.

Trains each algorithm for each seed (the algorithms of one seed concurrently, one process
each; runs already trained are kept), evaluates every model on 50 test episodes of its own
test-seed family, optionally also the checkpoint picked on validation episodes
(``--validation-episodes``, tools/select_checkpoint.py), and writes ``<out>/train_bench.md``
with, per run: steps, episodes and wall-clock time to a stable reward (the stabilisation
episode of agents.curves), total wall time, and the Table III comparison with 95%
confidence intervals over seeds (plus the scripted lane follower for reference).

Usage::

    python -m tools.train_bench --timesteps 200000 --seeds 0 1 2 --config agents/configs/bc-safe.yml \
        --validation-episodes 30 --out runs/train_bench_bcsafe
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
from pathlib import Path

from agents import compare, evaluate
from agents.curves import monitor_files
from tools import select_checkpoint

ROOT = Path(__file__).resolve().parents[1]


def _episode_times(run: Path) -> list[float]:
    times: list[float] = []
    for path in monitor_files(run):
        with path.open() as f:
            rows = [line for line in f if not line.startswith("#")]
        times += [float(r["t"]) for r in csv.DictReader(rows)]
    return times


def _trained(run: Path, timesteps: int) -> bool:
    summary = run / "training.json"
    return summary.is_file() and json.loads(summary.read_text())["timesteps"] >= timesteps and (run / "model.zip").is_file()


def _train_all(runs: dict[tuple[str, int], Path], args: argparse.Namespace) -> bool:
    """Train every (algo, seed) run not trained yet: the algorithms of one seed concurrently, seed after seed."""
    for seed in args.seeds:
        procs = []
        for (algo, s), run in runs.items():
            if s != seed or _trained(run, args.timesteps):
                continue
            cmd = [
                sys.executable,
                "-m",
                "agents.train",
                "--backend",
                "sumo",
                "--algo",
                algo,
                "--scenario",
                args.scenario,
                "--total-timesteps",
                str(args.timesteps),
                "--seed",
                str(seed),
                "--out",
                str(run),
            ]
            if args.config is not None:
                cmd += ["--config", str(args.config.resolve())]
            args.out.mkdir(parents=True, exist_ok=True)
            log_path = args.out / f"{algo}-s{seed}.log"
            procs.append((algo, subprocess.Popen(cmd, cwd=ROOT, stdout=log_path.open("w"), stderr=subprocess.STDOUT)))
            print(f"training {algo} seed {seed}: log {log_path}", flush=True)
        for algo, proc in procs:
            if proc.wait() != 0:
                print(f"training {algo} seed {seed} failed (exit {proc.returncode})", file=sys.stderr)
                return False
    return True


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.train_bench", description=__doc__.splitlines()[0])
    p.add_argument("--algos", nargs="+", default=["ppo", "trpo"], help="algorithms to train (default ppo trpo)")
    p.add_argument("--scenario", default="roundabout", help="scenario (default roundabout)")
    p.add_argument("--timesteps", type=int, default=150_000, help="env steps per run (default 150000)")
    p.add_argument("--episodes", type=int, default=50, help="test episodes per model (default 50)")
    p.add_argument("--seeds", type=int, nargs="+", default=[0], help="training seeds (each tested on its own test seeds)")
    p.add_argument("--out", type=Path, default=Path("runs/train_bench"), help="results folder (default runs/train_bench)")
    p.add_argument("--config", type=Path, help="a train --config file for every run (hyperparams/env overrides)")
    p.add_argument(
        "--validation-episodes",
        type=int,
        default=0,
        help="also pick each run's best checkpoint on this many validation episodes "
        "(python -m tools.select_checkpoint) and test it",
    )
    p.add_argument("--skip-training", action="store_true", help="only evaluate and report existing runs")
    args = p.parse_args(argv)
    runs = {(a, s): args.out / f"{args.scenario}-sumo-{a}-s{s}" for s in args.seeds for a in args.algos}
    if not args.skip_training and not _train_all(runs, args):
        return 1
    lines = [
        "| algorithm | seed | steps | episodes | stable from episode | wall time to stable | total wall time |",
        "|---|---|---|---|---|---|---|",
    ]
    evals = []
    for (algo, seed), run in runs.items():
        summary = json.loads((run / "training.json").read_text())
        stable = summary["stable_from_episode"]
        times = _episode_times(run)
        to_stable = f"{times[stable - 1] / 60:.1f} min" if stable and stable <= len(times) else "not stable"
        lines.append(
            f"| {algo.upper()} | {seed} | {summary['timesteps']} | {summary['episodes']} | {stable or '-'} | "
            f"{to_stable} | {summary['wall_time_s'] / 60:.1f} min |"
        )
        evaluate.main([str(run), "--episodes", str(args.episodes), "--no-progress"])
        evals.append(run / "eval")
        if args.validation_episodes > 0:
            chosen = select_checkpoint.select(run, args.validation_episodes, progress=False)
            lines[-1] += f" selected: step {chosen['selected']['steps']}"
            out = run / "selected" / "eval"
            evaluate.main(
                [
                    str(run / "selected"),
                    "--episodes",
                    str(args.episodes),
                    "--seed",
                    str(seed),
                    "--out",
                    str(out),
                    "--label",
                    f"{algo} (validation-selected)",
                    "--no-progress",
                ]
            )
            evals.append(out)
    baseline = args.out / "lane-follower"
    evaluate.main(
        [
            "--controller",
            "lane-follower",
            "--scenario",
            args.scenario,
            "--episodes",
            str(args.episodes),
            "--seed",
            "0",
            "--out",
            str(baseline),
            "--no-progress",
        ]
    )
    compare.main([*(str(e) for e in evals), str(baseline), "--out", str(args.out / "compare")])
    report = "\n".join(lines) + "\n\n" + (args.out / "compare" / "compare.md").read_text()
    (args.out / "train_bench.md").write_text(report)
    print(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
