"""Pick a run's best checkpoint on validation episodes, never on the test episodes.

Evaluates the final model and every checkpoint of a run folder on ``--episodes``
validation episodes (``evaluate --split validation``: seeds of their own, disjoint from
every test seed, :mod:`agents.seeds`, so the choice never sees a test episode) and copies the
one with the highest driving score (ties: the later one) with the run's config to
``<run>/selected/``, a run folder ``evaluate`` accepts. Writes ``<run>/selection.json``
with every candidate's validation scores.

``--min-steps N`` leaves out the checkpoints of the first N steps (a policy still learning to drive); the final
model is always a candidate.

Usage::

    python -m tools.select_checkpoint runs/roundabout-sumo-ppo-s0 --episodes 30
    python -m tools.select_checkpoint runs/AF-s0 --episodes 100 --min-steps 200000
    evaluate runs/roundabout-sumo-ppo-s0/selected --episodes 50     # the test, on the test seeds
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import sys
from pathlib import Path

from agents import evaluate


def candidates(run: Path, min_steps: int = 0) -> list[tuple[int, Path]]:
    """(training step, model file) of every checkpoint from ``min_steps`` on and the final model, by step."""
    found = []
    for path in run.glob("checkpoints/model_*_steps.zip"):
        match = re.search(r"model_(\d+)_steps", path.name)
        if match and int(match.group(1)) >= min_steps:
            found.append((int(match.group(1)), path))
    if (run / "model.zip").is_file():
        summary = run / "training.json"
        steps = json.loads(summary.read_text())["timesteps"] if summary.is_file() else max((s for s, _ in found), default=0) + 1
        found.append((int(steps), run / "model.zip"))
    return sorted(found)


def select(run: Path, episodes: int, progress: bool = True, min_steps: int = 0) -> dict:
    rows = []
    for steps, path in candidates(run, min_steps):
        out = run / "selection" / f"step{steps}"
        result = evaluate.evaluate(
            evaluate.build_parser().parse_args(
                [
                    str(path),
                    "--episodes",
                    str(episodes),
                    "--split",
                    "validation",
                    "--out",
                    str(out),
                    "--plots",
                    "0",
                    "--no-progress",
                ]
            )
        )
        rows.append(
            {
                "steps": steps,
                "model": str(path),
                "driving_score": result["driving_score"],
                "total": result["total"],
                "success_rate": result["success_rate"],
                "collisions": result["collisions"],
                "right_of_way_violations": result.get("right_of_way_violations", 0),
            }
        )
        if progress:
            print(
                f"step {steps}: validation driving score {result['driving_score']:.4f}, success {result['success_rate']:.0%}, "
                f"{result['collisions']} collisions, {rows[-1]['right_of_way_violations']} violations, "
                f"Table III total {result['total']:.4f}",
                flush=True,
            )
    if not rows:
        raise SystemExit(f"select_checkpoint: no model or checkpoint in {run}")
    best = max(rows, key=lambda r: (r["driving_score"], r["steps"]))
    target = run / "selected"
    target.mkdir(exist_ok=True)
    shutil.copy(best["model"], target / "model.zip")
    shutil.copy(run / "config.yaml", target / "config.yaml")
    summary = {"split": "validation", "episodes": episodes, "min_steps": min_steps, "selected": best, "candidates": rows}
    (run / "selection.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"selected step {best['steps']} (validation driving score {best['driving_score']:.4f}): {target}/")
    return summary


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.select_checkpoint", description=__doc__.splitlines()[0])
    p.add_argument("run", type=Path, help="run folder whose checkpoints are compared")
    p.add_argument("--episodes", type=int, default=30, help="validation episodes per checkpoint (default 30)")
    p.add_argument("--min-steps", type=int, default=0, help="leave out the checkpoints before this step (default 0)")
    args = p.parse_args(argv)
    if not (args.run / "config.yaml").is_file():
        print(f"select_checkpoint: {args.run} is not a run folder (no config.yaml)", file=sys.stderr)
        return 2
    if args.min_steps < 0:
        print(f"select_checkpoint: --min-steps must be >= 0, got {args.min_steps}", file=sys.stderr)
        return 2
    select(args.run, args.episodes, min_steps=args.min_steps)
    return 0


if __name__ == "__main__":
    sys.exit(main())
