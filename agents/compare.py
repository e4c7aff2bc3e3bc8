"""``compare``: evaluation results -> one table that leads with the headline, keeps Table III, and says who beats whom.

Rows are models and baselines (the ``label`` of each eval.json; with scenario, backend
or demand added when the inputs mix them); several results under one label are its runs
(training seeds, each tested on its own test family). Columns:

* the **headline**: success rate and driving score (:mod:`agents.scores`), the mean over
  every episode of the row's runs with a 95% hierarchical bootstrap interval over runs and
  episodes (:mod:`agents.stats`; the interquartile mean is in compare.json); collisions at
  fault / not at fault, summed;
* the paper's **Table III**, exactly: each run's eq. 13 collision score, lane-centering,
  efficiency, comfort, energy and weighted total, averaged over runs, with a bootstrap
  interval over runs;
* the **probability of improvement** of every model over every baseline: P(an episode of
  the model scores a higher driving score than an episode of the baseline), with its
  interval. "Beats" is said only where the whole interval is above 1/2.

The best value per column is in bold; privileged baselines (which read what the
observation lacks) are marked and never bolded.

Example::

    compare runs/*/eval/roundabout-sumo/eval.json runs/baselines/roundabout-sumo --out results/
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from agents import stats
from agents.ahp import INDICATORS
from agents.atomic import write_text
from agents.metrics import LABELS
from sumo_env.errors import ConfigError, SumoEnvError

TABLE_III = (*INDICATORS, "total")
HEADERS = {**LABELS, "collision": "collision (eq. 13)", "total": "Table III total"}
#: Keys an eval.json must have for compare to read it.
REQUIRED = ("label", "backend", "scenario", "indicators", "total", "episode_records", "weights")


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


def read_result(path: Path) -> dict[str, Any]:
    """An eval.json, or a one-line error for a file that is not one."""
    try:
        data = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: not an eval.json ({getattr(exc, 'msg', None) or 'not text'})") from exc
    except OSError as exc:
        raise ConfigError(f"{path}: cannot be read ({exc.strerror})") from exc
    if not isinstance(data, dict) or any(key not in data for key in REQUIRED):
        missing = [k for k in REQUIRED if not isinstance(data, dict) or k not in data]
        raise ConfigError(f"{path}: not an eval.json written by evaluate (missing {', '.join(missing)})")
    if "driving_score" not in data:
        raise ConfigError(f"{path}: an eval.json from before the driving score; evaluate the model again")
    return data


def compare(paths: list[Path]) -> dict[str, Any]:
    files = _inputs(paths)
    if not files:
        raise ConfigError("no evaluation results given")
    return table_from_results([read_result(f) for f in files])


def _row_name(result: dict[str, Any], mixed: dict[str, bool]) -> str:
    extra = []
    if mixed["where"]:
        extra.append(f"{result['scenario']}, {result['backend']}")
    if mixed["demand"]:
        extra.append(f"demand x{result.get('demand_scale', 1.0):g}")
    return result["label"] + (f" ({'; '.join(extra)})" if extra else "")


def table_from_results(results: list[dict[str, Any]]) -> dict[str, Any]:
    """The comparison of evaluation results (module docstring) as data."""
    weights = {json.dumps(r["weights"], sort_keys=True) for r in results}
    if len(weights) > 1:
        raise ConfigError("the results were scored with different Table III weights (--weights): compare like with like")
    mixed = {
        "where": len({(r["backend"], r["scenario"]) for r in results}) > 1,
        "demand": len({r.get("demand_scale", 1.0) for r in results}) > 1,
    }
    groups: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for r in results:
        groups[_row_name(r, mixed)].append(r)
    rows = {name: _row(members) for name, members in groups.items()}
    baselines = [n for n, r in rows.items() if r["baseline"]]
    for row in rows.values():
        row["improvement"] = {}
        if row["baseline"]:
            continue
        for base in baselines:
            row["improvement"][base] = stats.improvement_ci(row["episode_scores"], rows[base]["episode_scores"])
    first = results[0]
    return {
        "rows": rows,
        "scenario": None if mixed["where"] else first["scenario"],
        "backend": None if mixed["where"] else first["backend"],
        "weights": first["weights"],
    }


def _row(members: list[dict[str, Any]]) -> dict[str, Any]:
    scores = [np.array([e["driving_score"] for e in m["episode_records"]]) for m in members]
    success = [np.array([float(e["success"]) for e in m["episode_records"]]) for m in members]
    row: dict[str, Any] = {
        "n": len(members),
        "episodes": sum(len(s) for s in scores),
        "baseline": members[0].get("controller") is not None,
        "privileged": bool(members[0].get("privileged", False)),
        "success_rate": stats.bootstrap_ci(success),
        "driving_score": stats.bootstrap_ci(scores),
        "driving_score_iqm": stats.bootstrap_ci(scores, stats.iqm),
        "collisions_at_fault": int(sum(m["collisions_at_fault"] for m in members)),
        "collisions_not_at_fault": int(sum(m["collisions_not_at_fault"] for m in members)),
        "episode_scores": scores,
    }
    for column in TABLE_III:
        per_run = [float(m["indicators"][column]) if column in INDICATORS else float(m["total"]) for m in members]
        row[column] = stats.bootstrap_ci([np.array([v]) for v in per_run])
    return row


def _cell(value: tuple[float, float, float], percent: bool = False) -> str:
    point, low, high = value
    if percent:
        text = f"{100 * point:.1f}%" + (f" [{100 * low:.1f}, {100 * high:.1f}]" if high > low else "")
    else:
        text = f"{point:.4f}" + (f" [{low:.4f}, {high:.4f}]" if high > low else "")
    return text


def markdown(table: dict[str, Any]) -> str:
    rows = table["rows"]
    learned = {n: r for n, r in rows.items() if not r["privileged"]}
    columns = ("success_rate", "driving_score", *TABLE_III)
    best = {c: max((r[c][0] for r in learned.values()), default=math.nan) for c in columns}

    def cell(row: dict[str, Any], column: str) -> str:
        text = _cell(row[column], percent=column == "success_rate")
        bold = not row["privileged"] and len(rows) > 1 and math.isclose(row[column][0], best[column])
        return f"**{text}**" if bold else text

    header = ["row", "runs", "episodes", "success", "driving score", "collisions (at fault / not)"]
    header += [HEADERS[c] for c in TABLE_III]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for name, row in rows.items():
        label = name + (" *(privileged)*" if row["privileged"] else "")
        collisions = f"{row['collisions_at_fault']} / {row['collisions_not_at_fault']}"
        cells = [label, str(row["n"]), str(row["episodes"]), cell(row, "success_rate"), cell(row, "driving_score"),
                 collisions, *(cell(row, c) for c in TABLE_III)]  # fmt: skip
        lines.append("| " + " | ".join(cells) + " |")
    notes = [
        "Success and driving score: the mean over every episode of a row's runs, with a 95% bootstrap interval over "
        "runs and episodes (agents.stats); Table III: the mean of the runs' values, with a 95% bootstrap interval "
        "over runs; best per column in bold (privileged baselines excluded)."
    ]
    improvements = [(n, r) for n, r in rows.items() if r["improvement"]]
    if improvements:
        lines += ["", "| probability of improvement (driving score, per episode) | " + " | ".join(
            next(iter(improvements))[1]["improvement"]) + " |"]  # fmt: skip
        lines.append("|---|" + "---|" * len(next(iter(improvements))[1]["improvement"]))
        for name, row in improvements:
            cells = []
            for value in row["improvement"].values():
                text = f"{value[0]:.3f} [{value[1]:.3f}, {value[2]:.3f}]"
                cells.append(f"**{text}** (beats)" if value[1] > 0.5 else text)
            lines.append(f"| {name} over ... | " + " | ".join(cells) + " |")
        notes.append(
            "P(an episode of the row scores a higher driving score than an episode of the column; ties count one half), "
            "with a 95% bootstrap interval; 'beats' where the whole interval is above 0.5."
        )
    return "\n".join(lines) + "\n\n" + "\n".join(notes) + "\n"


def chart(table: dict[str, Any], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = table["rows"]
    names = list(rows)
    columns = ("success_rate", "driving_score", *TABLE_III)
    x = np.arange(len(columns))
    width = 0.8 / max(1, len(names))
    fig, ax = plt.subplots(figsize=(11, 4.5))
    for i, name in enumerate(names):
        row = rows[name]
        means = [row[c][0] for c in columns]
        errors = np.array([[row[c][0] - row[c][1], row[c][2] - row[c][0]] for c in columns]).T
        ax.bar(x + (i - (len(names) - 1) / 2) * width, means, width, yerr=errors, capsize=2, label=name,
               hatch="//" if row["privileged"] else None)  # fmt: skip
    ax.set_xticks(x, ["success", "driving score", *(HEADERS[c] for c in TABLE_III)], rotation=15)
    ax.axvline(1.5, color="grey", lw=0.8)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("score (higher is better)")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    where = f" on {table['scenario']} ({table['backend']})" if table["scenario"] else ""
    ax.set_title(f"Headline (left) and the paper's Table III (right){where}; bars: 95% bootstrap intervals")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def to_json(table: dict[str, Any]) -> dict[str, Any]:
    rows = {name: {k: v for k, v in row.items() if k != "episode_scores"} for name, row in table["rows"].items()}
    return {**table, "rows": rows}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="compare", description="Compare evaluation results: headline, Table III, who beats whom.")
    p.add_argument("results", nargs="+", type=Path, help="eval.json files or folders holding them")
    p.add_argument("--out", type=Path, default=Path("runs/compare"), help="folder for compare.md, compare.json, compare.png")
    args = p.parse_args(argv)
    try:
        table = compare(args.results)
    except SumoEnvError as exc:
        print(f"compare: error: {exc}", file=sys.stderr)
        return 2
    text = markdown(table)
    write_text(args.out / "compare.md", text)
    write_text(args.out / "compare.json", json.dumps(to_json(table), indent=2) + "\n")
    chart(table, args.out / "compare.png")
    print(text)
    print(f"written: {args.out / 'compare.md'}, {args.out / 'compare.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
