"""Training curves of several runs side by side: rolling success rate and episode length over env steps.

Runs given as ``LABEL=RUN_DIR`` (several runs under one label are seeds: drawn in one colour).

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
from sumo_env.cli import run_cli
from sumo_env.errors import SumoEnvError


def plot(groups: dict[str, list[Path]], out: Path, window: int = 200) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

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
    ax_s.set(xlabel="env steps", ylabel=f"success rate (rolling mean, {window} episodes)", ylim=(0, 1.02))
    ax_l.set(xlabel="env steps", ylabel=f"episode length, steps (rolling mean, {window})")
    from matplotlib.ticker import EngFormatter

    for ax in (ax_s, ax_l):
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
