"""Pick a run's best checkpoint on validation episodes, never on the test episodes.

Evaluates the final model and every checkpoint of a run folder on ``--episodes``
validation episodes (``evaluate --split validation``: seeds of their own, disjoint from
every test seed, :mod:`agents.seeds`, so the choice never sees a test episode) and copies the
one with the highest driving score (ties: the later one) with the run's config to
``<run>/selected/``, a run folder ``evaluate`` accepts. Writes ``<run>/selection.json``
with every candidate's validation scores.

Usage::

    python -m tools.select_checkpoint runs/roundabout-sumo-ppo-s0 --episodes 30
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


def candidates(run: Path) -> list[tuple[int, Path]]:
    """(training step, model file) of every checkpoint and the final model, by step."""
    found = []
    for path in run.glob("checkpoints/model_*_steps.zip"):
        match = re.search(r"model_(\d+)_steps", path.name)
        if match:
            found.append((int(match.group(1)), path))
    if (run / "model.zip").is_file():
        summary = run / "training.json"
        steps = json.loads(summary.read_text())["timesteps"] if summary.is_file() else max((s for s, _ in found), default=0) + 1
        found.append((int(steps), run / "model.zip"))
    return sorted(found)


def select(run: Path, episodes: int, progress: bool = True) -> dict:
    rows = []
    for steps, path in candidates(run):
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
            }
        )
        if progress:
            print(
                f"step {steps}: validation driving score {result['driving_score']:.4f}, success {result['success_rate']:.0%}, "
                f"{result['collisions']} collisions, Table III total {result['total']:.4f}",
                flush=True,
            )
    if not rows:
        raise SystemExit(f"select_checkpoint: no model or checkpoint in {run}")
    best = max(rows, key=lambda r: (r["driving_score"], r["steps"]))
    target = run / "selected"
    target.mkdir(exist_ok=True)
    shutil.copy(best["model"], target / "model.zip")
    shutil.copy(run / "config.yaml", target / "config.yaml")
    summary = {"split": "validation", "episodes": episodes, "selected": best, "candidates": rows}
    (run / "selection.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"selected step {best['steps']} (validation driving score {best['driving_score']:.4f}): {target}/")
    return summary


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.select_checkpoint", description=__doc__.splitlines()[0])
    p.add_argument("run", type=Path, help="run folder whose checkpoints are compared")
    p.add_argument("--episodes", type=int, default=30, help="validation episodes per checkpoint (default 30)")
    args = p.parse_args(argv)
    if not (args.run / "config.yaml").is_file():
        print(f"select_checkpoint: {args.run} is not a run folder (no config.yaml)", file=sys.stderr)
        return 2
    select(args.run, args.episodes)
    return 0


if __name__ == "__main__":
    sys.exit(main())
