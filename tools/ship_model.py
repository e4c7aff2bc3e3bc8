"""Copy a trained model into ``models/<scenario>-<backend>-<algo>/`` with its config and its test report.

The folder is a run folder ``evaluate`` accepts (``model.zip`` + ``config.yaml``); the report is a fresh
evaluation of the copied model on ``--episodes`` test episodes of its own family (``report.md``,
``report.json``: the ``eval.md`` / ``eval.json`` of ``agents.evaluate``, without per-episode records), so
what is shipped is what was measured. An existing folder is never replaced: remove it first.

Usage::

    python -m tools.ship_model runs/exp/teacher-v1-s0 --episodes 100     # -> models/roundabout-sumo-ppo/
    python -m tools.ship_model models/roundabout-sumo-ppo --refresh     # its report measured again, in place
    python -m tools.ship_model runs/scratch-row-s0 --suffix scratch     # -> models/roundabout-sumo-ppo-scratch/
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import re
import shutil
import sys
import tempfile
from pathlib import Path

import yaml

from agents import atomic, evaluate
from sumo_env.cli import run_cli
from sumo_env.errors import SumoEnvError
from sumo_env.scenarios import load_scenario

MODELS = Path(__file__).resolve().parent.parent / "models"


def ship(run: Path, episodes: int, models: Path = MODELS, label: str | None = None, suffix: str | None = None) -> Path:
    model, run_dir = evaluate.model_location(run)
    config_path = run_dir / "config.yaml"
    if not model.is_file() or not config_path.is_file():
        raise SumoEnvError(f"{run} is not a run folder (needs model.zip and config.yaml)")
    try:
        config = yaml.safe_load(config_path.read_text())
        name = f"{load_scenario(config['scenario']).name}-{config.get('backend', 'sumo')}-{config['algo']}"
        if suffix:
            name += f"-{suffix}"
    except (yaml.YAMLError, KeyError, TypeError) as exc:
        raise SumoEnvError(f"{config_path} is not a run config ({type(exc).__name__}: {exc})") from None
    target = models / name
    if target.exists():
        raise SumoEnvError(f"{target} exists; remove it first to replace it")
    with tempfile.TemporaryDirectory(dir=models) as tmp:
        staging = Path(tmp) / name
        staging.mkdir()
        shutil.copy(model, staging / "model.zip")
        shutil.copy(config_path, staging / "config.yaml")
        out = Path(tmp) / "eval"
        argv = [str(staging), "--episodes", str(episodes), "--plots", "0", "--no-progress", "--out", str(out)]
        with contextlib.redirect_stdout(io.StringIO()):  # its "written:" line names the staging folder
            result = evaluate.evaluate(evaluate.build_parser().parse_args(argv + (["--label", label] if label else [])))
        result.pop("episode_records", None)
        result["model"] = f"models/{name}"
        atomic.write_text(staging / "report.json", json.dumps(result, indent=2) + "\n")
        shutil.copy(out / "eval.md", staging / "report.md")
        staging.rename(target)
    print((target / "report.md").read_text())
    return target


def refresh(folder: Path, episodes: int, label: str | None = None) -> Path:
    """Measure a shipped model's report again (after the scoring rules changed), in place; the label is kept."""
    if not (folder / "model.zip").is_file() or not (folder / "config.yaml").is_file():
        raise SumoEnvError(f"{folder} is not a shipped model folder (needs model.zip and config.yaml)")
    if label is None and (folder / "report.json").is_file():
        try:
            label = json.loads((folder / "report.json").read_text()).get("label")
        except ValueError:
            label = None
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "eval"
        argv = [str(folder), "--episodes", str(episodes), "--plots", "0", "--no-progress", "--out", str(out)]
        with contextlib.redirect_stdout(io.StringIO()):
            result = evaluate.evaluate(evaluate.build_parser().parse_args(argv + (["--label", label] if label else [])))
        result.pop("episode_records", None)
        result["model"] = f"models/{folder.name}"
        atomic.write_text(folder / "report.json", json.dumps(result, indent=2) + "\n")
        atomic.write_text(folder / "report.md", (out / "eval.md").read_text())
    print((folder / "report.md").read_text())
    return folder


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.ship_model", description=__doc__.splitlines()[0])
    p.add_argument("run", type=Path, help="a run folder, or a model .zip inside one or in its checkpoints/")
    p.add_argument("--episodes", type=int, default=100, help="test episodes of the report (default 100)")
    p.add_argument("--label", default=None, help="the row name in the report")
    p.add_argument("--models", type=Path, default=MODELS, help="where the model folders live (default: models/)")
    p.add_argument("--suffix", help="appended to the folder name: models/<scenario>-<backend>-<algo>-<suffix>/ (e.g. scratch)")
    p.add_argument(
        "--refresh",
        action="store_true",
        help="RUN is a shipped model folder: measure its report again, in place (after the scores changed)",
    )
    args = p.parse_args(argv)
    return run_cli("ship_model", lambda: _main(args))


def _main(args: argparse.Namespace) -> None:
    if args.episodes < 1:
        raise SumoEnvError(f"--episodes must be >= 1, got {args.episodes}")
    if args.refresh:
        target = refresh(args.run, args.episodes, args.label)
    else:
        if args.suffix is not None and not re.fullmatch(r"[a-z0-9][a-z0-9-]{0,30}", args.suffix):
            raise SumoEnvError(f"--suffix takes lower-case letters, digits and dashes, got {args.suffix!r}")
        args.models.mkdir(parents=True, exist_ok=True)
        target = ship(args.run, args.episodes, args.models, args.label, args.suffix)
    print(f"shipped: {target}/")


if __name__ == "__main__":
    sys.exit(main())
