"""``sweep``: a YAML grid of train + evaluate trials run as Ray Tune trials.

With no ``--address`` a local Ray instance is started (and stopped) by the command itself;
with ``--address`` it joins an existing cluster. Each trial trains one configuration with
one seed (``agents.train``) and evaluates it (``agents.evaluate``) on test seeds. The sweep
writes ``results.md`` / ``results.json`` (mean and 95% confidence interval over seeds per
configuration, failed trials with their error) and ``best.yml``, usable as
``train --config``. A trial that raises is reported as failed; the sweep completes.

Grid file::

    backend: sumo
    scenario: roundabout
    total_timesteps: 100000
    episodes: 50              # test episodes per trial
    seeds: [0, 1, 2]
    algo: ppo                 # or a list under grid
    grid:                     # every combination is one configuration
      algo: [ppo, trpo]
      hyperparams.learning_rate: [3.0e-4, 1.0e-3]
      env.reward.collision: [-10.0, -20.0]

Ray is an optional extra: ``pip install -e '.[sweep]' in a checkout (the project's sweep extra)``.
"""

from __future__ import annotations

import argparse
import copy
import hashlib
import itertools
import json
import sys
import traceback
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents import algorithms, runconfig, stats
from agents.runconfig import read_yaml
from sumo_env.cli import run_cli
from sumo_env.errors import ConfigError, SumoEnvError
from sumo_env.scenarios import load_scenario

GRID_KEYS = ("backend", "scenario", "total_timesteps", "episodes", "seeds", "algo", "grid", "hyperparams", "env", "pretrain")
GRID_PREFIXES = ("algo", "hyperparams.", "env.", "pretrain.")
METRICS = ("driving_score", "success_rate", "total", "collision", "mean_return")


def load_grid(path: Path) -> dict[str, Any]:
    data = read_yaml(path, "sweep file")
    unknown = sorted(set(data) - set(GRID_KEYS))
    if unknown:
        raise ConfigError(f"sweep file {path}: unknown key(s) {', '.join(unknown)}; known: {', '.join(GRID_KEYS)}")
    grid = data.get("grid") or {}
    if not isinstance(grid, dict):
        raise ConfigError(f"sweep file {path}: grid must be a mapping of grid keys to lists, got {grid!r}")
    for key, values in grid.items():
        if not isinstance(key, str) or not (key == "algo" or key.startswith(GRID_PREFIXES[1:])):
            raise ConfigError(
                f"sweep file {path}: grid key {key!r} must be 'algo', 'hyperparams.NAME', 'env.NAME' or 'pretrain.NAME'"
            )
        if not isinstance(values, list) or not values:
            raise ConfigError(f"sweep file {path}: grid key {key!r} needs a non-empty list of values")
    seeds = data.get("seeds", [0])
    if not isinstance(seeds, list) or not seeds or not all(isinstance(s, int) and not isinstance(s, bool) for s in seeds):
        raise ConfigError(f"sweep file {path}: seeds must be a non-empty list of integers, got {seeds!r}")
    if len(set(seeds)) < len(seeds):
        raise ConfigError(f"sweep file {path}: seeds lists a seed twice ({seeds}): each seed is one trial")
    for key, default, low in (("total_timesteps", 100_000, 0), ("episodes", 50, 1)):
        value = data.get(key, default)
        if isinstance(value, bool) or not isinstance(value, int) or value < low:
            raise ConfigError(f"sweep file {path}: {key} must be an integer >= {low}, got {value!r}")
    for key in ("backend", "scenario", "algo"):
        if key in data and not isinstance(data[key], str):
            raise ConfigError(f"sweep file {path}: {key} must be a string, got {data[key]!r}")
    for key in ("hyperparams", "env", "pretrain"):
        if data.get(key) is not None and not isinstance(data[key], dict):
            raise ConfigError(f"sweep file {path}: {key} must be a mapping, got {data[key]!r}")
    return {
        "backend": data.get("backend", "sumo"),
        "scenario": str(data.get("scenario", "roundabout")),
        "total_timesteps": data.get("total_timesteps", 100_000),
        "episodes": data.get("episodes", 50),
        "seeds": seeds,
        "algo": data.get("algo", "ppo"),
        "hyperparams": dict(data.get("hyperparams") or {}),
        "env": dict(data.get("env") or {}),
        "pretrain": dict(data["pretrain"]) if data.get("pretrain") is not None else None,
        "grid": grid,
    }


def configurations(grid: dict[str, Any]) -> list[dict[str, Any]]:
    """Every combination of the grid: {"name", "algo", "hyperparams", "env", "pretrain"}."""
    keys = list(grid["grid"])
    out = []
    for values in itertools.product(*(grid["grid"][k] for k in keys)) if keys else [()]:
        config = {
            "algo": grid["algo"],
            "hyperparams": copy.deepcopy(grid["hyperparams"]),
            "env": copy.deepcopy(grid["env"]),
            "pretrain": copy.deepcopy(grid.get("pretrain")),
        }
        for key, value in zip(keys, values, strict=True):
            if key == "algo":
                config["algo"] = value
            else:
                section, *path = key.split(".")
                if config[section] is None:  # a pretrain.NAME grid key without a pretrain section
                    config[section] = {}
                node = config[section]
                for part in path[:-1]:
                    node = node.setdefault(part, {})
                node[path[-1]] = value
        if config["algo"] not in algorithms.ALGORITHMS:
            raise ConfigError(f"sweep: unknown algorithm {config['algo']!r}; known: {', '.join(algorithms.names())}")
        name = ",".join(f"{k}={v}" for k, v in zip(keys, values, strict=True)) or "base"
        out.append({"name": name, **config})
    return out


def check_trials(grid: dict[str, Any], configs: list[dict[str, Any]]) -> None:
    """Every grid point as train would resolve it, before anything starts: a typo is one error, not N failed trials."""
    scenario = load_scenario(grid["scenario"])
    for config in configs:
        for seed in grid["seeds"]:
            try:
                runconfig.build(
                    config["algo"],
                    grid["backend"],
                    scenario,
                    _config_file(config),
                    seed=seed,
                    total_timesteps=grid["total_timesteps"],
                )
            except SumoEnvError as exc:
                raise ConfigError(f"sweep: configuration {config['name']} (seed {seed}): {exc}") from exc


def trial_key(config: dict[str, Any], seed: int, grid: dict[str, Any]) -> str:
    """A trial's key, from what it trains and tests (its train --config content, backend, scenario, budget, test
    episodes) and its seed, not from its place in the grid: after the grid changes, ``--resume`` runs exactly the
    trials whose content is new and reuses the ones recorded with the same content."""
    content = {
        "config": _config_file(config),
        "backend": grid["backend"],
        "scenario": grid["scenario"],
        "total_timesteps": grid["total_timesteps"],
        "episodes": grid["episodes"],
    }
    digest = hashlib.sha256(json.dumps(content, sort_keys=True, default=str).encode()).hexdigest()[:12]
    return f"{digest}-s{seed}"


def _config_file(trial: dict[str, Any]) -> dict[str, Any]:
    """The train --config content of a trial (or of the best configuration)."""
    out = {"algo": trial["algo"], "hyperparams": trial["hyperparams"], "env": trial["env"]}
    if trial.get("pretrain") is not None:
        out["pretrain"] = trial["pretrain"]
    return out


def run_trial(trial: dict[str, Any]) -> dict[str, Any]:
    """Train one configuration with one seed, evaluate it; returns the metrics (raises on failure)."""
    from agents import evaluate, train

    run = Path(trial["out"])
    run.parent.mkdir(parents=True, exist_ok=True)
    config_file = run.parent / f"{run.name}.config.yml"  # beside the run folder, which train wants empty or new
    config_file.write_text(yaml.safe_dump(_config_file(trial)))
    args = train.build_parser().parse_args(
        [
            "--backend",
            trial["backend"],
            "--algo",
            trial["algo"],
            "--scenario",
            trial["scenario"],
            "--total-timesteps",
            str(trial["total_timesteps"]),
            "--seed",
            str(trial["seed"]),
            "--config",
            str(config_file),
            "--out",
            str(run),
            "--no-progress",
            "--force",
        ]
    )
    train.train(args)
    eval_args = evaluate.build_parser().parse_args(
        [str(run), "--episodes", str(trial["episodes"]), "--no-progress", "--plots", "0"]
    )
    result = evaluate.evaluate(eval_args)
    return {
        "driving_score": result["driving_score"],
        "total": result["total"],
        "collision": result["indicators"]["collision"],
        "success_rate": result["success_rate"],
        "mean_return": result["mean_return"],
    }


def _trainable(config: dict[str, Any]) -> dict[str, Any]:
    try:
        return {**run_trial(config["trial"]), "failed": False}
    except Exception as exc:  # noqa: BLE001 - a failed trial is a result, reported in the table
        return {
            "failed": True,
            "error": f"{type(exc).__name__}: {' '.join(str(exc).split())}"[:300],
            "traceback": traceback.format_exc()[-2000:],
        }


RECORD_FILE = "trials.jsonl"


def _read_records(out: Path) -> dict[str, dict[str, Any]]:
    """Finished trials by key (a line cut short by a crash is skipped)."""
    records: dict[str, dict[str, Any]] = {}
    path = out / RECORD_FILE
    if path.is_file():
        for line in path.read_text().splitlines():
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue
            records[row["key"]] = row
    return records


def sweep(
    grid_file: Path, out: Path, address: str | None = None, num_cpus: int | None = None, resume: bool = False
) -> dict[str, Any]:
    """Run the grid; every finished trial is recorded at once, so an interrupted sweep keeps them and ``resume``
    runs only the rest. Returns the summary (``summary["interrupted"]`` after Ctrl-C)."""
    try:
        import ray
        from ray import tune
    except ImportError as exc:
        raise ConfigError("sweep needs Ray: pip install -e '.[sweep]' in a checkout (the project's sweep extra)") from exc
    grid = load_grid(grid_file)
    configs = configurations(grid)
    check_trials(grid, configs)
    out = out.resolve()
    records = _read_records(out)
    if records and not resume:
        raise ConfigError(f"sweep folder {out} holds results already: continue it with --resume, or choose a new --out")
    trials = [
        {
            **c,
            "key": trial_key(c, seed, grid),
            "seed": seed,
            "backend": grid["backend"],
            "scenario": grid["scenario"],
            "total_timesteps": grid["total_timesteps"],
            "episodes": grid["episodes"],
        }
        for c in configs
        for seed in grid["seeds"]
    ]
    for trial in trials:  # its folder is named by its key
        trial["out"] = str(out / "trials" / trial["key"])
    if len({t["key"] for t in trials}) < len(trials):
        raise ConfigError("sweep: two grid points train the same configuration (a grid key lists a value twice?)")
    pending = [t for t in trials if t["key"] not in records]
    stale = len(set(records) - {t["key"] for t in trials})
    if stale:
        print(
            f"sweep: {stale} recorded trial(s) of {out} are not in this grid any more; the tables leave them out", file=sys.stderr
        )
    interrupted = False
    if pending:
        out.mkdir(parents=True, exist_ok=True)
        started_here = not ray.is_initialized()
        if started_here:  # no dashboard; Ray's own servers listen on every interface (docs/reliability.md)
            local = {} if address else {"num_cpus": num_cpus}
            ray.init(address=address, include_dashboard=False, log_to_driver=False, **local)
        try:
            tuner = tune.Tuner(
                tune.with_resources(_trainable, {"cpu": 1}),
                param_space={"trial": tune.grid_search(pending)},
                run_config=tune.RunConfig(
                    storage_path=str(out / "ray"), name="sweep", verbose=1, callbacks=[_Recorder(out, configs)]
                ),
            )
            tuner.fit()
        except KeyboardInterrupt:
            interrupted = True
        finally:
            if started_here:
                ray.shutdown()
    records = _read_records(out)
    interrupted = interrupted or len(records) < len(trials)
    summary = summarise(
        [records[t["key"]] for t in trials if t["key"] in records], configs, out, missing=len(trials) - len(records)
    )
    summary["interrupted"] = interrupted
    return summary


class _RecorderBase:
    """Writes each finished trial to trials.jsonl and the tables again (a Ray Tune callback)."""

    def __init__(self, out: Path, configs: list[dict[str, Any]]):
        self.out, self.configs = out, configs

    def on_trial_complete(self, iteration: int, trials: list, trial: Any, **info: Any) -> None:
        config = trial.config["trial"]
        metrics = {k: v for k, v in (trial.last_result or {}).items() if k in (*METRICS, "failed", "error")}
        if not metrics:
            metrics = {"failed": True, "error": "the trial returned no result"}
        row = {"key": config["key"], "name": config["name"], "seed": config["seed"], "trial": config, **metrics}
        with (self.out / RECORD_FILE).open("a") as f:
            f.write(json.dumps(row, default=str) + "\n")
        records = _read_records(self.out)
        summarise(list(records.values()), self.configs, self.out)

    def on_trial_error(self, iteration: int, trials: list, trial: Any, **info: Any) -> None:
        config = trial.config["trial"]
        row = {
            "key": config["key"],
            "name": config["name"],
            "seed": config["seed"],
            "trial": config,
            "failed": True,
            "error": "the trial's actor died",
        }
        with (self.out / RECORD_FILE).open("a") as f:
            f.write(json.dumps(row, default=str) + "\n")


def _Recorder(out: Path, configs: list[dict[str, Any]]) -> Any:
    from ray.tune import Callback

    return type("Recorder", (_RecorderBase, Callback), {})(out, configs)


def summarise(rows: list[dict[str, Any]], configs: list[dict[str, Any]], out: Path, missing: int = 0) -> dict[str, Any]:
    """results.md/json and best.yml from the trials' rows (``missing``: trials not run yet, after an interruption)."""
    table = []
    for config in configs:
        mine = [r for r in rows if r["name"] == config["name"]]
        ok = [r for r in mine if not r.get("failed")]
        entry: dict[str, Any] = {"name": config["name"], "seeds": len(mine), "failed": len(mine) - len(ok)}
        for metric in METRICS:
            entry[metric] = stats.bootstrap_ci([np.array([r[metric]]) for r in ok]) if ok else None
        entry["errors"] = sorted({r.get("error", "") for r in mine if r.get("failed")})
        table.append(entry)
    scored = [e for e in table if e["driving_score"] is not None]
    best = max(scored, key=lambda e: e["driving_score"][0]) if scored else None
    out.mkdir(parents=True, exist_ok=True)
    lines = [
        "| configuration | seeds | failed | driving score | success | Table III total | collision (eq. 13) | mean return |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for e in table:
        cells = [f"{e[m][0]:.4f} [{e[m][1]:.4f}, {e[m][2]:.4f}]" if e[m] is not None else "-" for m in METRICS]
        mark = "**" if best is not None and e is best else ""
        lines.append(f"| {mark}{e['name']}{mark} | {e['seeds']} | {e['failed']} | " + " | ".join(cells) + " |")
    failures = [f"- {r['name']} seed {r['seed']}: {r.get('error', '')}" for r in rows if r.get("failed")]
    text = "\n".join(lines) + "\n\nMean over seeds with a 95% bootstrap interval over seeds (agents.stats).\n"
    if failures:
        text += "\nFailed trials:\n" + "\n".join(failures) + "\n"
    if missing:
        text += f"\n{missing} trial(s) not run yet (the sweep was interrupted): sweep FILE --out {out} --resume runs them.\n"
    (out / "results.md").write_text(text)
    clean_rows = [{k: v for k, v in r.items() if k != "traceback"} for r in rows]
    (out / "results.json").write_text(json.dumps({"configurations": table, "trials": clean_rows}, indent=2, default=str) + "\n")
    summary: dict[str, Any] = {"table": table, "rows": rows, "markdown": text, "best": None}
    if best is not None:
        chosen = next(c for c in configs if c["name"] == best["name"])
        best_config = _config_file(chosen)
        (out / "best.yml").write_text(f"# best configuration of the sweep: {best['name']}\n" + yaml.safe_dump(best_config))
        summary["best"] = best_config
    return summary


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="sweep", description="Run a grid of train + evaluate trials on Ray Tune.")
    p.add_argument("grid", type=Path, help="sweep YAML file")
    p.add_argument("--address", help="join this Ray cluster (default: start a local instance)")
    p.add_argument("--num-cpus", type=int, help="CPUs of the local Ray instance (default: all)")
    p.add_argument("--out", type=Path, help="results folder (default runs/sweep-<grid name>)")
    p.add_argument("--resume", action="store_true", help="run only the trials the folder has no result for")
    args = p.parse_args(argv)
    out = args.out or Path("runs") / f"sweep-{args.grid.stem}"
    return run_cli("sweep", lambda: _main(args, out), interrupted=f"the finished trials are in {out}; --resume runs the rest")


def _main(args: argparse.Namespace, out: Path) -> int:
    summary = sweep(args.grid, out, args.address, args.num_cpus, resume=args.resume)
    print(summary["markdown"])
    print(f"written: {out / 'results.md'}, {out / 'results.json'}" + (f", {out / 'best.yml'}" if summary["best"] else ""))
    return 130 if summary["interrupted"] else 0


if __name__ == "__main__":
    sys.exit(main())
