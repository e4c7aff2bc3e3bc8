"""``compare``: several evaluation results -> one Table III-style table and a chart.

Rows are algorithms (the ``label`` of each eval.json; with backend/scenario added when
the inputs mix them), columns the five indicators, the weighted total and the success
rate. With several results per row (several training seeds) a cell is the mean and its
95% confidence interval (Student t). The best mean per column is in bold.

Example::

    compare runs/*/eval/roundabout-sumo/eval.json --out results/
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

from agents.ahp import INDICATORS
from agents.metrics import LABELS
from sumo_env.errors import ConfigError, SumoEnvError

COLUMNS = (*INDICATORS, "total", "success_rate")
HEADERS = {**LABELS, "collision": "collision", "total": "total", "success_rate": "success"}
#: Two-sided 95% Student t critical values by degrees of freedom.
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262, 10: 2.228,
       12: 2.179, 15: 2.131, 20: 2.086, 25: 2.060, 30: 2.042}  # fmt: skip


def t_critical(df: int) -> float:
    if df <= 0:
        return math.nan
    known = [d for d in T95 if d <= df]
    return T95[max(known)] if df <= 30 else 1.96


def mean_ci(values: list[float]) -> tuple[float, float]:
    """(mean, half-width of the 95% confidence interval; 0 for one value)."""
    mean = statistics.fmean(values)
    if len(values) < 2:
        return mean, 0.0
    return mean, t_critical(len(values) - 1) * statistics.stdev(values) / math.sqrt(len(values))


def _inputs(paths: list[Path]) -> list[Path]:
    files: list[Path] = []
    for path in paths:
        if path.is_dir():
            found = sorted(path.glob("**/eval.json"))
            if not found:
                raise ConfigError(f"{path}: no eval.json below it (run evaluate first)")
            files += found
        elif path.is_file():
            files.append(path)
        else:
            raise ConfigError(f"{path}: no such file or folder")
    return files


def _value(result: dict[str, Any], column: str) -> float:
    return float(result["indicators"][column]) if column in INDICATORS else float(result[column])


def compare(paths: list[Path]) -> dict[str, Any]:
    results = []
    for file in _inputs(paths):
        try:
            results.append(json.loads(file.read_text()))
        except json.JSONDecodeError as exc:
            raise ConfigError(f"{file}: not an eval.json ({exc.msg})") from exc
    if not results:
        raise ConfigError("no evaluation results given")
    mixed = len({(r["backend"], r["scenario"]) for r in results}) > 1
    groups: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for r in results:
        name = r["label"] + (f" ({r['scenario']}, {r['backend']})" if mixed else "")
        groups[name].append(r)
    rows = {}
    for name, members in groups.items():
        rows[name] = {"n": len(members), **{c: mean_ci([_value(m, c) for m in members]) for c in COLUMNS}}
    return {
        "rows": rows,
        "scenario": None if mixed else results[0]["scenario"],
        "backend": None if mixed else results[0]["backend"],
    }


def markdown(table: dict[str, Any]) -> str:
    rows = table["rows"]
    best = {c: max(r[c][0] for r in rows.values()) for c in COLUMNS}
    header = "| algorithm | n | " + " | ".join(HEADERS[c] for c in COLUMNS) + " |"
    lines = [header, "|" + "---|" * (len(COLUMNS) + 2)]
    for name, row in rows.items():
        cells = []
        for c in COLUMNS:
            mean, ci = row[c]
            text = f"{mean:.4f}" + (f" ± {ci:.4f}" if row["n"] > 1 else "")
            cells.append(f"**{text}**" if math.isclose(mean, best[c]) and len(rows) > 1 else text)
        lines.append(f"| {name} | {row['n']} | " + " | ".join(cells) + " |")
    note = "Mean ± 95% confidence interval over the runs of a row (Student t)." if any(r["n"] > 1 for r in rows.values()) else ""
    return "\n".join(lines) + ("\n\n" + note if note else "") + "\n"


def chart(table: dict[str, Any], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    rows = table["rows"]
    names = list(rows)
    x = np.arange(len(COLUMNS))
    width = 0.8 / max(1, len(names))
    fig, ax = plt.subplots(figsize=(9, 4))
    for i, name in enumerate(names):
        means = [rows[name][c][0] for c in COLUMNS]
        errors = [rows[name][c][1] for c in COLUMNS]
        ax.bar(x + (i - (len(names) - 1) / 2) * width, means, width, yerr=errors, capsize=3, label=name)
    ax.set_xticks(x, [HEADERS[c] for c in COLUMNS], rotation=15)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("score (higher is better)")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    where = f" on {table['scenario']} ({table['backend']})" if table["scenario"] else ""
    ax.set_title(f"Test indicators{where}")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="compare", description="Table III-style comparison of evaluation results.")
    p.add_argument("results", nargs="+", type=Path, help="eval.json files or folders holding them")
    p.add_argument("--out", type=Path, default=Path("runs/compare"), help="folder for compare.md, compare.json, compare.png")
    args = p.parse_args(argv)
    try:
        table = compare(args.results)
    except SumoEnvError as exc:
        print(f"compare: error: {exc}", file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    text = markdown(table)
    (args.out / "compare.md").write_text(text)
    (args.out / "compare.json").write_text(json.dumps(table, indent=2) + "\n")
    chart(table, args.out / "compare.png")
    print(text)
    print(f"written: {args.out / 'compare.md'}, {args.out / 'compare.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
