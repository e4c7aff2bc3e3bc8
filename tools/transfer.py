"""Transfer study (the paper's Table IV, with objective scores) and the cross-simulator matrix.

Evaluates each given roundabout-trained model, and the scripted lane follower as a
reference, on the roundabout, highway-v0 and merge-v0 scenarios (the paper's transfer tasks
as highway-env defines them) of both backends, with the
behaviour scores of :mod:`agents.metrics` in place of the paper's expert ratings
(lane-keeping, car-following, lane changes/merging, success). From the roundabout cells it
builds the cross-simulator matrix: rows = where a model was trained, columns = the
simulator it is tested on.

Writes ``<out>/transfer.md`` and ``transfer.json``, ``transfer.png`` (bar charts of the
scores per scenario and backend) and ``distributions.png`` (time headway and TTC box
plots), plus every cell's eval.json under ``<out>/cells/``.

Usage::

    python -m tools.transfer runs/best-sumo [runs/best-highway] --episodes 20 --out results/transfer
    python -m tools.transfer --report-only --episodes 20 --out results/transfer   # tables and plots again
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

from agents import evaluate
from agents.metrics import BEHAVIOUR_LABELS, format_value
from sumo_env.backends import BACKENDS

SCENARIOS = ("roundabout", "highway-v0", "merge-v0")
BACKEND_NAMES = {"sumo": "SUMO", "highway": "highway-env"}
#: behaviour scores in the transfer table (the full set is in transfer.json and each cell's eval.md)
TABLE_KEYS = (
    "abs_lane_offset",
    "abs_heading_error_deg",
    "out_of_lane_share",
    "headway_median",
    "headway_below_1s_share",
    "speed_tracking_rmse",
    "ttc_p5",
    "ttc_below_3s_share",
    "lane_changes_per_episode",
)


def _label(run: Path) -> str:
    import yaml

    config = yaml.safe_load((run / "config.yaml").read_text())
    return f"{config['algo'].upper()} ({BACKEND_NAMES[config['backend']]}-trained)"


def run_cells(models: dict[str, Path | None], episodes: int, seed: int, out: Path) -> dict[str, dict[str, Any]]:
    """Evaluate every model on every scenario x backend; {model label: {"scenario/backend": eval result}}."""
    cells: dict[str, dict[str, Any]] = {}
    jobs = [(label, run, s, b) for label, run in models.items() for s in SCENARIOS for b in BACKENDS]
    started = time.time()
    for k, (label, run, scenario, backend) in enumerate(jobs, 1):
        slug = "".join(c if c.isalnum() else "-" for c in label.lower()).strip("-")
        cell_out = out / "cells" / slug / f"{scenario}-{backend}"
        args = [str(run)] if run is not None else ["--controller", "lane-follower"]
        args += [
            "--backend",
            backend,
            "--scenario",
            scenario,
            "--episodes",
            str(episodes),
            "--seed",
            str(seed),
            "--out",
            str(cell_out),
            "--plots",
            "1",
            "--no-progress",
        ]
        t0 = time.time()
        result = evaluate.evaluate(evaluate.build_parser().parse_args(args))
        cells.setdefault(label, {})[f"{scenario}/{backend}"] = result
        print(
            f"[{k}/{len(jobs)}] {label} on {scenario} ({BACKEND_NAMES[backend]}): success {result['success_rate']:.0%}, "
            f"{result['collisions']} collisions ({time.time() - t0:.0f} s, {time.time() - started:.0f} s so far)",
            flush=True,
        )
    return cells


def transfer_table(cells: dict[str, dict[str, Any]], episodes: int) -> str:
    units = {key: (label, unit) for key, label, unit in BEHAVIOUR_LABELS}
    header = ["model", "scenario", "simulator", "success", "collisions", "mean speed", *(units[k][0] for k in TABLE_KEYS)]
    lines = [
        f"Each cell: {episodes} test episodes (seeds disjoint from training).",
        "",
        "| " + " | ".join(header) + " |",
        "|" + "---|" * len(header),
    ]
    for label, results in cells.items():
        for scenario in SCENARIOS:
            for backend in BACKENDS:
                r = results[f"{scenario}/{backend}"]
                d = r["behaviour"]
                row = [
                    label,
                    scenario,
                    BACKEND_NAMES[backend],
                    f"{r['success_rate']:.0%}",
                    str(r["collisions"]),
                    f"{r['mean_speed']:.1f} m/s",
                    *(format_value(d[k], units[k][1]) for k in TABLE_KEYS),
                ]
                lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def cross_matrix(cells: dict[str, dict[str, Any]], scenario: str = "roundabout") -> str:
    lines = [
        f"Rows: the model; columns: the simulator it is tested on ({scenario}). Cells: success rate / "
        "collision score (eq. 13) / Table III total.",
        "",
        "| model | " + " | ".join(f"tested on {BACKEND_NAMES[b]}" for b in BACKENDS) + " |",
        "|---|" + "---|" * len(BACKENDS),
    ]
    for label, results in cells.items():
        row = [label]
        for backend in BACKENDS:
            r = results[f"{scenario}/{backend}"]
            row.append(f"{r['success_rate']:.0%} / {r['indicators']['collision']:.2f} / {r['total']:.3f}")
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def plot(cells: dict[str, dict[str, Any]], out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    names = [f"{s}\n{BACKEND_NAMES[b]}" for s in SCENARIOS for b in BACKENDS]
    keys = [
        ("success_rate", "success rate", None),
        ("abs_lane_offset", "mean abs. lane offset (m)", "behaviour"),
        ("abs_heading_error_deg", "mean abs. heading error (deg)", "behaviour"),
        ("headway_median", "median time headway (s)", "behaviour"),
        ("ttc_below_3s_share", "time with TTC < 3 s", "behaviour"),
        ("lane_changes_per_episode", "lane changes per episode", "behaviour"),
    ]
    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    x = np.arange(len(names))
    width = 0.8 / max(1, len(cells))
    for ax, (key, title, section) in zip(axes.flat, keys, strict=True):
        for i, (label, results) in enumerate(cells.items()):
            values = []
            for s in SCENARIOS:
                for b in BACKENDS:
                    r = results[f"{s}/{b}"]
                    v = r[section][key] if section else r[key]
                    values.append(np.nan if v is None else v)
            ax.bar(x + (i - (len(cells) - 1) / 2) * width, values, width, label=label)
        ax.set_title(title)
        ax.set_xticks(x, names, fontsize=8)
        ax.grid(axis="y", alpha=0.3)
    axes.flat[0].legend(fontsize=8)
    fig.suptitle("Transfer of roundabout-trained models: objective behaviour scores")
    fig.tight_layout()
    bars = out / "transfer.png"
    fig.savefig(bars, dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(len(cells), 2, figsize=(14, 3.2 * len(cells)), squeeze=False)
    for row, (label, results) in enumerate(cells.items()):
        for col, (sample, title, cap) in enumerate((("headway", "time headway (s)", 6.0), ("ttc", "TTC (s)", 20.0))):
            data = [np.clip(results[f"{s}/{b}"]["behaviour"]["samples"][sample], 0, cap) for s in SCENARIOS for b in BACKENDS]
            ax = axes[row][col]
            ax.boxplot([d if len(d) else [np.nan] for d in data], showfliers=False)
            ax.set_xticks(range(1, len(names) + 1), names, fontsize=8)
            ax.set_title(f"{label}: {title}, clipped at {cap:.0f} s", fontsize=10)
            ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    dist = out / "distributions.png"
    fig.savefig(dist, dpi=110)
    plt.close(fig)
    return [bars, dist]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.transfer", description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="*", type=Path, help="run folders of roundabout-trained models (SUMO- and/or highway-trained)")
    p.add_argument("--episodes", type=int, default=20, help="test episodes per scenario (default 20)")
    p.add_argument("--seed", type=int, default=0, help="test-seed family")
    p.add_argument("--no-baseline", action="store_true", help="skip the scripted lane follower")
    p.add_argument("--out", type=Path, default=Path("results/transfer"), help="results folder (default results/transfer)")
    p.add_argument("--report-only", action="store_true", help="rewrite the tables and plots from <out>/transfer.json")
    args = p.parse_args(argv)
    if args.report_only:
        cells = json.loads((args.out / "transfer.json").read_text())
        report(cells, args.episodes, args.out)
        return 0
    if not args.runs:
        print("transfer: give at least one run folder (or --report-only)", file=sys.stderr)
        return 2
    for run in args.runs:
        if not (run / "config.yaml").is_file():
            print(f"transfer: {run} is not a run folder (no config.yaml)", file=sys.stderr)
            return 2
    models: dict[str, Path | None] = {}
    for run in args.runs:
        label = _label(run)
        models[label if label not in models else f"{label} {run}"] = run  # two runs of one kind stay two rows
    if not args.no_baseline:
        models["lane follower (scripted)"] = None
    args.out.mkdir(parents=True, exist_ok=True)
    cells = run_cells(models, args.episodes, args.seed, args.out)
    slim = {
        label: {cell: {k: v for k, v in r.items() if k != "episode_records"} for cell, r in res.items()}
        for label, res in cells.items()
    }
    (args.out / "transfer.json").write_text(json.dumps(slim, indent=1) + "\n")
    report(cells, args.episodes, args.out)
    return 0


def report(cells: dict[str, dict[str, Any]], episodes: int, out: Path) -> None:
    """transfer.md (tables and figure links) and the figures."""
    text = "## Transfer: roundabout-trained models on roundabout, highway-v0 and merge-v0\n\n" + transfer_table(cells, episodes)
    text += "\n## Cross-simulator matrix\n\n" + cross_matrix(cells)
    images = plot(cells, out)
    text += "\n" + "\n".join(f"![{img.stem}]({img.name})" for img in images) + "\n"
    (out / "transfer.md").write_text(text)
    print(text)
    print(f"written: {out / 'transfer.md'}, {out / 'transfer.json'}, {', '.join(str(i) for i in images)}")


if __name__ == "__main__":
    sys.exit(main())
