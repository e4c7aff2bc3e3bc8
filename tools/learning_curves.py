"""Training curves of several runs side by side: rolling success rate and episode length over env steps.

Runs given as ``LABEL=RUN_DIR`` (several runs under one label are seeds: drawn in one colour). Where a run
has a Lagrange multiplier (``lagrangian.json``), two more panels show the constraint: the training cost per
episode (safety events, the mean over the last ``COST_WINDOW`` multiplier steps, weighted by their episodes)
against the budget, and the multiplier (with a success floor, its arrival multiplier dashed beside it).

Usage::

    python -m tools.learning_curves "from scratch=runs/scratch-s0" "teacher.yml=runs/teacher-s0" --out curves.png
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from agents.atomic import write_with
from agents.curves import read_episodes, rolling_mean
from agents.lagrangian import LagrangianConfig, history
from agents.runconfig import read_yaml
from sumo_env.cli import run_cli
from sumo_env.config import from_mapping
from sumo_env.errors import SumoEnvError

#: Multiplier steps (rollouts) the cost panel's mean runs over.
COST_WINDOW = 10


def windowed_cost(rows: list[dict[str, float]], window: int = COST_WINDOW) -> np.ndarray:
    """Per multiplier step: the mean cost per episode over it and the ``window - 1`` before it, each step weighted
    by the episodes it averaged (a step without an episode adds nothing)."""
    episodes = np.array([r["episodes"] for r in rows], dtype=float)
    cost = np.array([r["episode_cost"] for r in rows], dtype=float) * episodes
    kernel = np.ones(window)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.convolve(cost, kernel)[: len(rows)] / np.convolve(episodes, kernel)[: len(rows)]


def cost_limit(run: Path) -> float | None:
    """The cost budget of a run's config (its ``lagrangian`` section, the default where it names none), None for a
    run without a constraint or a config."""
    path = run / "config.yaml"
    if not path.is_file():
        return None
    section = read_yaml(path, "run config").get("lagrangian")
    return from_mapping(LagrangianConfig, section, where=f"{path}: lagrangian").cost_limit if section else None


def plot(groups: dict[str, list[Path]], out: Path, window: int = 200) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    histories = {run: history(run) for runs in groups.values() for run in runs}
    constrained = any(h for h in histories.values())
    floors = False
    if constrained:
        fig, ((ax_s, ax_l), (ax_c, ax_m)) = plt.subplots(2, 2, figsize=(11, 8))
    else:
        fig, (ax_s, ax_l) = plt.subplots(1, 2, figsize=(11, 4))
    for i, (label, runs) in enumerate(groups.items()):
        colour = f"C{i}"
        for k, run in enumerate(runs):
            episodes = read_episodes(run)
            if len(episodes["length"]) == 0:
                raise SumoEnvError(f"{run}: no finished episode in its monitor files")
            steps = np.cumsum(episodes["length"])
            ax_s.plot(
                steps, rolling_mean(episodes["success"].astype(float), window), colour, lw=1.2, label=label if k == 0 else None
            )
            ax_l.plot(steps, rolling_mean(episodes["length"].astype(float), window), colour, lw=1.2)
            rows = histories[run]
            if constrained and rows:
                at = [r["steps"] for r in rows]
                ax_c.plot(at, windowed_cost(rows), colour, lw=1.2)
                ax_m.plot(at, [r["multiplier"] for r in rows], colour, lw=1.2)
                if "success_multiplier" in rows[0]:  # a success floor: its arrival multiplier, dashed
                    ax_m.plot(at, [r["success_multiplier"] for r in rows], colour, lw=1.0, ls="--")
                    floors = True
    axes = [ax_s, ax_l]
    if constrained:
        for budget in sorted({b for b in (cost_limit(run) for run in histories) if b is not None}):
            ax_c.axhline(budget, color="grey", ls="--", lw=1.0, label=f"budget {budget:g}")
        if ax_c.get_legend_handles_labels()[0]:
            ax_c.legend(loc="upper right", fontsize=8)
        axes += [ax_c, ax_m]
        ax_c.set(xlabel="env steps", ylabel=f"training cost per episode (mean of {COST_WINDOW} rollouts)")
        ax_c.set_yscale("symlog", linthresh=0.01)
        ax_c.set_ylim(bottom=0.0)  # a cost is never negative
        ax_m.set(xlabel="env steps", ylabel="Lagrange multiplier" + (" (dashed: the arrival floor's)" if floors else ""))
    ax_s.set(xlabel="env steps", ylabel=f"success rate (rolling mean, {window} episodes)", ylim=(0, 1.02))
    ax_l.set(xlabel="env steps", ylabel=f"episode length, steps (rolling mean, {window})")
    from matplotlib.ticker import EngFormatter

    for ax in axes:
        ax.grid(alpha=0.3)
        ax.xaxis.set_major_formatter(EngFormatter(sep=""))  # 400k, not 400000 running into its neighbours
    ax_s.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    write_with(out, lambda tmp: fig.savefig(tmp, format="png", dpi=110))
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.learning_curves", description=__doc__.splitlines()[0])
    p.add_argument(
        "runs",
        nargs="+",
        metavar="LABEL=RUN_DIR",
        help="run folders with their labels (one label on several runs: one colour)",
    )
    p.add_argument("--window", type=int, default=200, help="episodes of the rolling mean")
    p.add_argument("--out", type=Path, required=True, help="PNG file to write")
    args = p.parse_args(argv)
    return run_cli("learning_curves", lambda: _main(args))


def _main(args: argparse.Namespace) -> None:
    groups: dict[str, list[Path]] = defaultdict(list)
    for item in args.runs:
        label, sep, run = item.rpartition("=")
        if not sep or not label:
            raise SumoEnvError(f"expected LABEL=RUN_DIR, got {item!r}")
        if not (Path(run) / "monitor.csv").is_file():
            raise SumoEnvError(f"{run}: no monitor.csv (not a run folder)")
        groups[label].append(Path(run))
    if args.window < 1:
        raise SumoEnvError(f"--window must be >= 1, got {args.window}")
    plot(groups, args.out, args.window)
    print(f"written: {args.out}")


if __name__ == "__main__":
    sys.exit(main())
