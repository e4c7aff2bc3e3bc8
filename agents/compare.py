"""``compare``: evaluation results -> one table that leads with the headline, keeps Table III, and says who beats whom.

Rows are models and baselines (the ``label`` of each eval.json; with scenario, backend,
split or demand added when the inputs mix them, and the recipe id when two training
recipes share a label, so that they are never pooled); several results under one label
and recipe are its runs (training seeds) and, within a run, its test families. Rows are ranked **safety first**: by
the safety events per 1,000 crossings (at-fault collisions plus right-of-way violations; a
crossing is an episode that reached the exit or ended in a collision, so a car that never
moves crosses nothing and ranks last), then by the driving score. Columns:

* **safety**: the safety events per 1,000 crossings with a 95% interval;
* the **headline**: success rate and driving score (:mod:`agents.scores`), the mean over
  every episode of the row's runs with a 95% hierarchical bootstrap interval over runs, then
  test families, then episodes (:mod:`agents.stats`; the interquartile mean is in
  compare.json); collisions at fault / not at fault and right-of-way violations, summed;
  with three families or more, the interval a fresh family's mean should fall in, and how
  many of the row's families fall inside the interval the others give (the check that the
  interval holds on seeds it did not see);
* the paper's **Table III**, exactly: each run's eq. 13 collision score, lane-centering,
  efficiency, comfort, energy and weighted total, averaged over runs, with a bootstrap
  interval over runs;
* the **probability of improvement** of every model over every baseline of the same scenario,
  backend, demand and split (never across them): P(an episode of
  the model scores a higher driving score than an episode of the baseline), with its
  interval. "Beats" is said only where the whole interval is above 1/2 **and** the model's
  safety rate is shown not worse: the interval of (its rate - the baseline's) reaches no
  higher than 0. ``--reference LABEL`` adds a model row to the columns (a fine-tune's warm
  start: did the fine-tune improve on it?).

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
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from agents import stats
from agents.ahp import INDICATORS
from agents.atomic import write_text
from agents.metrics import LABELS, crossing
from sumo_env.cli import run_cli
from sumo_env.errors import ConfigError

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
    if "right_of_way_violations" not in data:
        raise ConfigError(f"{path}: an eval.json from before the right-of-way rules (fault, infractions); evaluate again")
    _check_result(path, data)
    return data


#: What compare reads of each episode record, with its type.
RECORD_FIELDS = {"driving_score": (int, float), "success": bool, "at_fault_collision": bool}


def _check_result(path: Path, data: dict[str, Any]) -> None:
    """The fields compare reads, with their types: an edited or truncated eval.json is one line, never a traceback
    or a "nan%" row."""

    def bad(what: str) -> ConfigError:
        return ConfigError(f"{path}: not an eval.json written by evaluate ({what})")

    for key in ("label", "backend", "scenario"):
        if not isinstance(data[key], str):
            raise bad(f"{key} is {data[key]!r}, not a name")
    if not isinstance(data["weights"], dict) or not isinstance(data["indicators"], dict):
        raise bad("weights and indicators must be mappings")
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in data["indicators"].values()):
        raise bad("an indicator is not a number")
    records = data["episode_records"]
    if not isinstance(records, list) or not records:
        raise bad("no episode records: an evaluation holds at least one episode")
    for k, record in enumerate(records):
        if not isinstance(record, dict):
            raise bad(f"episode record {k} is not a mapping")
        for key, kind in RECORD_FIELDS.items():
            value = record.get(key)
            if not isinstance(value, kind) or (kind is not bool and isinstance(value, bool)):
                raise bad(f"episode record {k}: {key} is {value!r}")
        if not 0.0 <= record["driving_score"] <= 1.0:
            raise bad(f"episode record {k}: driving_score {record['driving_score']!r} outside [0, 1]")
    for key in ("collisions_at_fault", "collisions_not_at_fault", "right_of_way_violations"):
        if not isinstance(data.get(key), int) or isinstance(data.get(key), bool) or data[key] < 0:
            raise bad(f"{key} is {data.get(key)!r}, not a count")


def compare(paths: list[Path], references: Sequence[str] = ()) -> dict[str, Any]:
    files = _inputs(paths)
    if not files:
        raise ConfigError("no evaluation results given")
    return table_from_results([read_result(f) for f in files], references)


def _row_name(result: dict[str, Any], mixed: dict[str, bool], recipes: dict[str, set]) -> str:
    extra = []
    if len(recipes[result["label"]]) > 1:  # two recipes under one label: one row each, never pooled as seeds
        extra.append(f"recipe {result.get('recipe') or 'unrecorded'}")
    if mixed["where"]:
        extra.append(f"{result['scenario']}, {result['backend']}")
    if mixed["split"]:
        extra.append(f"{result.get('split', 'test')} split")
    if mixed["demand"]:
        extra.append(f"demand x{result.get('demand_scale', 1.0):g}")
    return result["label"] + (f" ({'; '.join(extra)})" if extra else "")


def table_from_results(results: list[dict[str, Any]], references: Sequence[str] = ()) -> dict[str, Any]:
    """The comparison of evaluation results (module docstring) as data; ``references``: labels of model rows every
    other model is compared with too, as with a baseline (a fine-tune against its warm start)."""
    weights = {json.dumps(r["weights"], sort_keys=True) for r in results}
    if len(weights) > 1:
        raise ConfigError("the results were scored with different Table III weights (--weights): compare like with like")
    mixed = {
        "where": len({(r["backend"], r["scenario"]) for r in results}) > 1,
        "demand": len({r.get("demand_scale", 1.0) for r in results}) > 1,
        "split": len({r.get("split", "test") for r in results}) > 1,
    }
    recipes: dict[str, set] = defaultdict(set)
    for r in results:
        if r.get("controller") is None and r.get("policy") is None:
            recipes[r["label"]].add(r.get("recipe"))
    groups: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for r in results:
        groups[_row_name(r, mixed, recipes)].append(r)
    rows = {name: _row(members) for name, members in groups.items()}
    rows = dict(sorted(rows.items(), key=lambda item: (item[1]["safety_rate"][0], -item[1]["driving_score"][0])))
    unknown = [label for label in references if label not in rows]
    if unknown:
        raise ConfigError(f"--reference {unknown[0]!r} is no row of these results; rows: {', '.join(rows)}")
    baselines = [n for n, r in rows.items() if r["baseline"]] + [n for n in references if not rows[n]["baseline"]]
    for name, row in rows.items():
        row["improvement"] = {}
        row["safety_difference"] = {}
        row["beats"] = {}
        if row["baseline"]:
            continue
        for base in baselines:
            if base == name:
                continue
            if rows[base]["where"] != row["where"]:  # another scenario, backend, demand or split: no comparison
                continue
            improvement = stats.improvement_ci(row["episode_scores"], rows[base]["episode_scores"])
            row["improvement"][base] = improvement
            if not math.isfinite(rows[base]["safety_rate"][0]):  # a baseline that never crossed: no rate to be worse than
                row["beats"][base] = bool(improvement[1] > 0.5)
                continue
            difference = stats.difference_ci(row["episode_events"], rows[base]["episode_events"], statistic=_per_1000)
            row["safety_difference"][base] = difference
            row["beats"][base] = bool(improvement[1] > 0.5 and difference[2] <= 0.0)
    first = results[0]
    return {
        "rows": rows,
        "scenario": None if mixed["where"] else first["scenario"],
        "backend": None if mixed["where"] else first["backend"],
        "weights": first["weights"],
    }


def _runs(members: list[dict[str, Any]]) -> list[list[dict[str, Any]]]:
    """A row's results as runs (one per trained model, or per baseline), each a list of its test families."""
    runs: dict[Any, list[dict[str, Any]]] = defaultdict(list)
    for m in members:
        runs[(m.get("model"), m.get("controller"), m.get("policy"), m.get("train_seed"))].append(m)
    return list(runs.values())


def _per_1000(pairs: np.ndarray) -> float:
    return 1000.0 * stats.ratio(pairs)


def _row(members: list[dict[str, Any]]) -> dict[str, Any]:
    runs = _runs(members)

    def nested(value: Any) -> list[list[np.ndarray]]:
        return [[np.array([value(e) for e in m["episode_records"]], dtype=float) for m in run] for run in runs]

    scores = nested(lambda e: e["driving_score"])
    events = nested(crossing)  # (safety events, crossed) per episode
    families = [family for run in scores for family in run]
    safety = stats.bootstrap_ci(events, _per_1000)
    row: dict[str, Any] = {
        "n": len(runs),
        "families": len(families),
        "episodes": sum(len(f) for f in families),
        "baseline": members[0].get("controller") is not None,
        "where": (
            members[0]["scenario"],
            members[0]["backend"],
            float(members[0].get("demand_scale", 1.0)),
            members[0].get("split", "test"),
        ),
        "privileged": bool(members[0].get("privileged", False)),
        "safety_rate": safety,
        "crossings": int(sum(f[:, 1].sum() for run in events for f in run)),
        "success_rate": stats.bootstrap_ci(nested(lambda e: float(e["success"]))),
        "driving_score": stats.bootstrap_ci(scores),
        "driving_score_iqm": stats.bootstrap_ci(scores, stats.iqm),
        "collisions_at_fault": int(sum(m["collisions_at_fault"] for m in members)),
        "collisions_not_at_fault": int(sum(m["collisions_not_at_fault"] for m in members)),
        "right_of_way_violations": int(sum(m["right_of_way_violations"] for m in members)),
        "family_interval": stats.family_prediction_interval(families) if len(families) >= 3 else None,
        "families_inside": stats.leave_one_family_out(families) if len(families) >= 3 else None,
        "episode_scores": scores,
        "episode_events": events,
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


def safety_text(rate: tuple[float, float, float]) -> str:
    """A safety rate per 1,000 crossings with its interval, or "no crossing" for a driver that never crossed."""
    point, low, high = rate
    if not math.isfinite(point):
        return "no crossing"
    if math.isinf(high):  # some resamples have no crossing (a run that never moved): no upper bound
        return f"{point:.1f} [{low:.1f}, unbounded]"
    return f"{point:.1f}" + (f" [{low:.1f}, {high:.1f}]" if high > low else "")


def markdown(table: dict[str, Any]) -> str:
    rows = table["rows"]
    learned = {n: r for n, r in rows.items() if not r["privileged"]}
    columns = ("success_rate", "driving_score", *TABLE_III)
    best = {c: max((r[c][0] for r in learned.values()), default=math.nan) for c in columns}

    def cell(row: dict[str, Any], column: str) -> str:
        text = _cell(row[column], percent=column == "success_rate")
        bold = not row["privileged"] and len(rows) > 1 and math.isclose(row[column][0], best[column])
        return f"**{text}**" if bold else text

    header = [
        "row",
        "runs x families",
        "episodes",
        "safety events / 1,000 crossings",
        "success",
        "driving score",
        "collisions (at fault / not)",
        "right-of-way violations",
    ]
    header += [HEADERS[c] for c in TABLE_III]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for name, row in rows.items():
        label = name + (" *(privileged)*" if row["privileged"] else "")
        collisions = f"{row['collisions_at_fault']} / {row['collisions_not_at_fault']}"
        safety = safety_text(row["safety_rate"])
        cells = [
            label,
            f"{row['n']} x {row['families'] // max(1, row['n'])}"
            if row["families"] % max(1, row["n"]) == 0
            else f"{row['n']} runs, {row['families']} families",
            str(row["episodes"]),
            safety,
            cell(row, "success_rate"),
            cell(row, "driving_score"),
            collisions,
            str(row["right_of_way_violations"]),
            *(cell(row, c) for c in TABLE_III),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    notes = [
        "Rows ranked safety first: safety events (at-fault collisions + right-of-way violations) per 1,000 crossings "
        "(episodes that reached the exit or ended in a collision), then the driving score. Success and driving score: "
        "the mean over every episode of a row's runs, with a 95% bootstrap interval over runs, test families and "
        "episodes (agents.stats); Table III: the mean of the results' values, with a 95% bootstrap interval over "
        "them; best per column in bold (privileged baselines excluded)."
    ]
    checks = [(n, r) for n, r in rows.items() if r["families_inside"]]
    if checks:
        lines += [
            "",
            "| fresh-family check (driving score) | a fresh family's mean should fall in | families inside "
            "the interval of the others |",
            "|---|---|---|",
        ]
        for name, row in checks:
            low, high = row["family_interval"]
            inside, total = row["families_inside"]
            lines.append(f"| {name} | [{low:.4f}, {high:.4f}] | {inside} of {total} |")
        notes.append(
            "Fresh-family check: the 95% interval of one more family's mean (a family drawn, then its episodes), and "
            "how many of the row's families fall in the interval computed without them."
        )
    improvements = [(n, r) for n, r in rows.items() if r["improvement"]]
    bases = list(dict.fromkeys(base for _n, r in improvements for base in r["improvement"]))
    if improvements:
        lines += ["", "| probability of improvement (driving score, per episode) | " + " | ".join(bases) + " |"]
        lines.append("|---|" + "---|" * len(bases))
        for name, row in improvements:
            cells = []
            for base in bases:
                if base not in row["improvement"]:
                    cells.append("-")  # another scenario, backend or demand
                    continue
                value = row["improvement"][base]
                text = f"{value[0]:.3f} [{value[1]:.3f}, {value[2]:.3f}]"
                if row["beats"][base]:
                    cells.append(f"**{text}** (beats)")
                elif value[1] > 0.5:
                    cells.append(f"{text} (less safe)")
                else:
                    cells.append(text)
            lines.append(f"| {name} over ... | " + " | ".join(cells) + " |")
        notes.append(
            "P(an episode of the row scores a higher driving score than an episode of the column; ties count one half), "
            "with a 95% bootstrap interval; 'beats' where the whole interval is above 0.5 and the row's safety rate is "
            "shown not worse (the interval of its difference to the column's reaches no higher than 0); 'less safe' "
            "where the score is better but the safety rate is not shown not worse."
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
        ax.bar(
            x + (i - (len(names) - 1) / 2) * width,
            means,
            width,
            yerr=errors,
            capsize=2,
            label=name,
            hatch="//" if row["privileged"] else None,
        )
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


def safety_chart(table: dict[str, Any], out: Path) -> None:
    """Safety events per 1,000 crossings (x, lower is better) against the driving score (y), with both intervals:
    the safety-first view of the table (rows that never crossed are left out)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(13, 6))
    markers = {"privileged": "s", "baseline": "o", "model": "^"}
    for i, (name, row) in enumerate(table["rows"].items()):
        rate, score = row["safety_rate"], row["driving_score"]
        if not math.isfinite(rate[0]):
            continue
        kind = "privileged" if row["privileged"] else "baseline" if row["baseline"] else "model"
        ax.errorbar(
            rate[0],
            score[0],
            xerr=[[rate[0] - rate[1]], [max(0.0, rate[2] - rate[0])]],
            yerr=[[score[0] - score[1]], [score[2] - score[0]]],
            fmt=markers[kind],
            capsize=2,
            color=f"C{i % 10}",
            label=name + (" (privileged)" if row["privileged"] else ""),
            mfc="none" if kind == "privileged" else None,
        )
    ax.set_xlabel("safety events per 1,000 crossings (at-fault collisions + right-of-way violations; lower is better)")
    ax.set_ylabel("driving score")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    where = f" on {table['scenario']} ({table['backend']})" if table["scenario"] else ""
    ax.set_title(f"Safety first{where}: rows ranked by x, then y; bars: 95% bootstrap intervals", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def to_json(table: dict[str, Any]) -> dict[str, Any]:
    rows = {
        name: {k: v for k, v in row.items() if k not in ("episode_scores", "episode_events")}
        for name, row in table["rows"].items()
    }
    return {**table, "rows": rows}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="compare", description="Compare evaluation results: headline, Table III, who beats whom.")
    p.add_argument("results", nargs="+", type=Path, help="eval.json files or folders holding them")
    p.add_argument(
        "--out", type=Path, default=Path("runs/compare"), help="folder for compare.md, compare.json, compare.png, safety.png"
    )
    p.add_argument(
        "--reference",
        action="append",
        default=[],
        metavar="LABEL",
        help="a model row (its label) that every other model is compared with too, as with a baseline: e.g. a "
        "fine-tune's warm start (repeatable)",
    )
    args = p.parse_args(argv)
    return run_cli("compare", lambda: _main(args))


def _main(args: argparse.Namespace) -> int:
    table = compare(args.results, args.reference)
    text = markdown(table)
    write_text(args.out / "compare.md", text)
    write_text(args.out / "compare.json", json.dumps(to_json(table), indent=2) + "\n")
    chart(table, args.out / "compare.png")
    safety_chart(table, args.out / "safety.png")
    print(text)
    print(f"written: {args.out / 'compare.md'}, {args.out / 'compare.png'}, {args.out / 'safety.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
