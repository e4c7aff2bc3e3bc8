"""Parity: the same scripted controller through the same roundabout on both simulators.

Runs the lane follower on ``--episodes`` test episodes per backend (same seeds, the
paper's evaluation) and prints a side-by-side table of its metrics; ``--out`` keeps
both eval.json files and ``parity.md``.

Usage::

    python -m tools.parity --scenario roundabout --episodes 50
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from agents import evaluate

ROWS = [
    ("success rate", lambda r: r["success_rate"], "{:.0%}"),
    ("driving score", lambda r: r["driving_score"], "{:.4f}"),
    ("collisions at fault / not at fault", lambda r: (r["collisions_at_fault"], r["collisions_not_at_fault"]), "{0[0]} / {0[1]}"),
    ("collision score (eq. 13)", lambda r: r["indicators"]["collision"], "{:.4f}"),
    ("lane-centering", lambda r: r["indicators"]["lane_centering"], "{:.4f}"),
    ("efficiency", lambda r: r["indicators"]["efficiency"], "{:.4f}"),
    ("comfort", lambda r: r["indicators"]["comfort"], "{:.4f}"),
    ("energy", lambda r: r["indicators"]["energy"], "{:.4f}"),
    ("total (Table II weights)", lambda r: r["total"], "{:.4f}"),
    ("TTC within bound (>= 1.5 s)", lambda r: r["subscores"]["ttc_within_bound"], "{:.4f}"),
    ("mean speed (m/s)", lambda r: r["mean_speed"], "{:.2f}"),
    ("mean episode time (s)", lambda r: r["mean_episode_time"], "{:.1f}"),
]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.parity", description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="roundabout", help="scenario run on both backends (default roundabout)")
    p.add_argument("--episodes", type=int, default=100, help="test episodes per backend (default 100)")
    p.add_argument("--controller", default="lane-follower", help="scripted driver both backends run (default lane-follower)")
    p.add_argument("--out", type=Path, default=Path("runs/parity"), help="results folder (default runs/parity)")
    args = p.parse_args(argv)
    results = {}
    for backend in ("sumo", "highway"):
        out = args.out / backend
        code = evaluate.main(
            [
                "--controller",
                args.controller,
                "--backend",
                backend,
                "--scenario",
                args.scenario,
                "--episodes",
                str(args.episodes),
                "--seed",
                "0",
                "--out",
                str(out),
            ]
        )
        if code:
            return code
        results[backend] = json.loads((out / "eval.json").read_text())
    lines = [f"| {args.controller} on {args.scenario}, {args.episodes} test episodes | SUMO | highway-env |", "|---|---|---|"]
    for label, get, fmt in ROWS:
        lines.append(f"| {label} | {fmt.format(get(results['sumo']))} | {fmt.format(get(results['highway']))} |")
    table = "\n".join(lines) + "\n"
    (args.out / "parity.md").write_text(table)
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
