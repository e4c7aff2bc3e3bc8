"""``evaluate``: test a trained model (or a scripted controller) the way the paper does (section IV-B).

Runs ``--episodes`` test episodes (50 by default) on seeds disjoint from every training,
demonstration and validation seed (:mod:`agents.seeds`), then writes ``eval.json`` (indicators, total,
success rate, every episode) and ``eval.md`` (the table) and prints the table.

Examples::

    evaluate runs/roundabout-sumo-trpo-s0 --episodes 50
    evaluate runs/roundabout-sumo-trpo-s0 --backend highway
    evaluate --controller lane-follower --scenario roundabout
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from agents import runconfig, seeds
from agents.ahp import load_weights
from agents.atomic import write_text
from agents.envs import make_env
from agents.metrics import EpisodeRecorder, aggregate, markdown_table, records_as_dicts
from agents.runconfig import ALGOS, algorithm_class
from sumo_env.backends import BACKENDS
from sumo_env.controllers import CONTROLLERS, make_controller
from sumo_env.errors import ConfigError, SumoEnvError
from sumo_env.scenarios import Scenario, load_scenario


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="evaluate", description="Evaluate a model with the paper's test methodology.")
    p.add_argument("model", nargs="?", type=Path, help="run folder or model .zip")
    p.add_argument("--controller", choices=sorted(CONTROLLERS), help="evaluate a scripted controller instead of a model")
    p.add_argument("--algo", choices=ALGOS, help="algorithm of a bare model .zip (read from config.yaml otherwise)")
    p.add_argument("--backend", choices=BACKENDS, help="default: the run's backend")
    p.add_argument("--scenario", help="default: the run's scenario")
    p.add_argument("--episodes", type=int, default=50)
    p.add_argument("--seed", type=int, help="test-seed family (default: the run's seed); never a training seed")
    p.add_argument("--split", choices=seeds.SPLITS, default="test", help="test episodes (default) or validation episodes")
    p.add_argument("--weights", type=Path, help="YAML/JSON: weights or an AHP pairwise-comparison matrix")
    p.add_argument("--stochastic", action="store_true", help="sample actions instead of the deterministic policy")
    p.add_argument("--out", type=Path, help="output folder (default: <run>/eval/<scenario>-<backend>)")
    p.add_argument("--video", type=int, default=0, metavar="N", help="record the first N test episodes as GIFs")
    p.add_argument("--plots", type=int, default=1, metavar="N", help="trajectory and time-series plots of the first N episodes")
    p.add_argument("--label", help="row label in compare tables (default: the algorithm or controller)")
    p.add_argument("--no-progress", action="store_true")
    return p


def _load_run(path: Path, algo: str | None) -> tuple[Path, dict[str, Any]]:
    """(model file, run config as a mapping) for a run folder or a model zip."""
    if path.is_dir():
        model_path, run_dir = path / "model.zip", path
    else:
        model_path, run_dir = path, path.parent
        if path.parent.name == "checkpoints":  # a run's checkpoint: the run's config is one folder up
            run_dir = path.parent.parent
    if not model_path.is_file():
        raise ConfigError(f"no model at {model_path}")
    config: dict[str, Any] = runconfig.load(run_dir).to_dict() if (run_dir / "config.yaml").is_file() else {}
    if algo is not None:
        if config and config["algo"] != algo:
            raise ConfigError(f"--algo {algo} contradicts the run's algo {config['algo']} ({run_dir / 'config.yaml'})")
        config["algo"] = algo
    if "algo" not in config:
        raise ConfigError(f"{model_path}: no config.yaml beside it; say which algorithm with --algo")
    return model_path, config


def check_spaces(model: Any, env: Any, model_path: Path) -> None:
    """A clear error when the model was trained on other observation or action spaces than ``env`` has."""
    for kind in ("observation", "action"):
        expected, actual = getattr(model, f"{kind}_space"), getattr(env, f"{kind}_space")
        same = (
            expected.shape == actual.shape and np.allclose(expected.low, actual.low) and np.allclose(expected.high, actual.high)
        )
        if not same:
            raise ConfigError(
                f"model {model_path} was trained on {kind} space {expected} but this env has {actual}: "
                "evaluate with the env options it was trained with (e.g. neighbours)"
            )


def evaluate(args: argparse.Namespace) -> dict[str, Any]:
    if (args.model is None) == (args.controller is None):
        raise ConfigError("give a run folder / model file, or --controller NAME (one of them)")
    if args.episodes < 1:
        raise ConfigError(f"--episodes must be >= 1, got {args.episodes}")
    weights, weights_source = load_weights(args.weights)
    if args.model is not None:
        model_path, config = _load_run(args.model, args.algo)
        backend = args.backend or config.get("backend", "sumo")
        scenario = load_scenario(args.scenario or config.get("scenario", "roundabout"))
        env_options = dict(config.get("env") or {})
        seed = args.seed if args.seed is not None else int(config.get("seed", 0))
        label = config["algo"]
    else:
        backend, scenario, env_options = args.backend or "sumo", load_scenario(args.scenario or "roundabout"), {}
        seed = args.seed or 0
        label = args.controller
    seeds.check_run_seed(seed, "--seed (the test family)")
    seeds.episode_seed(args.split, seed, args.episodes - 1)  # the whole family fits
    label = args.label or label
    if args.video < 0 or args.plots < 0:
        raise ConfigError("--video and --plots take a number of episodes >= 0")
    out = args.out or _default_out(args, scenario, backend)
    env = make_env(backend, scenario, env_options, render_mode="rgb_array" if args.video else None)
    try:
        if args.model is not None:
            import torch

            torch.set_num_threads(1)
            model = algorithm_class(config["algo"]).load(model_path, device="cpu")
            check_spaces(model, env, model_path)
        else:
            model = make_controller(args.controller, env.unwrapped.config)
        episodes, samples, media = _run_episodes(
            env, model, lambda k: seeds.episode_seed(args.split, seed, k), args.episodes, deterministic=not args.stochastic,
            progress=not args.no_progress, out=out, video=args.video, plots=args.plots,
            title=f"{label} on {scenario.name} ({backend})",
        )  # fmt: skip
    finally:
        env.close()
    result = aggregate(episodes, weights, samples)
    result.update(
        {
            "label": label,
            "algo": label,
            "model": str(args.model) if args.model is not None else None,
            "train_backend": config.get("backend") if args.model is not None else None,
            "train_scenario": load_scenario(config["scenario"]).name if args.model is not None and "scenario" in config else None,
            "train_seed": config.get("seed") if args.model is not None else None,
            "backend": backend,
            "scenario": scenario.name,
            "seed": seed,
            "split": args.split,
            "weights": weights,
            "weights_source": weights_source,
            "deterministic": not args.stochastic,
            "media": [str(p.relative_to(out)) for p in media],
            "episode_records": records_as_dicts(episodes),
        }
    )
    out.mkdir(parents=True, exist_ok=True)
    write_text(out / "eval.json", json.dumps(result, indent=2) + "\n")
    title = f"{label} on {scenario.name} ({backend}), {result['episodes']} {args.split} episodes"
    table = markdown_table(result, title)
    write_text(out / "eval.md", table)
    print(table)
    print(f"written: {out / 'eval.json'}, {out / 'eval.md'}")
    return result


def _default_out(args: argparse.Namespace, scenario: Scenario, backend: str) -> Path:
    name = f"{scenario.name}-{backend}" + ("-validation" if args.split == "validation" else "")
    if args.model is not None:
        run = args.model if args.model.is_dir() else args.model.parent
        return run / "eval" / name
    return Path("runs") / f"controller-{args.controller}" / "eval" / name


def _run_episodes(
    env: Any, policy: Any, episode_seed: Any, n: int, deterministic: bool, progress: bool,
    out: Path, video: int = 0, plots: int = 0, title: str = "",
) -> tuple[list, list, list[Path]]:  # fmt: skip
    from tqdm.auto import tqdm

    from agents import plots as plotting

    episodes, samples, media = [], [], []
    bar = tqdm(range(n), unit="episode", disable=not progress, mininterval=0.5 if sys.stderr.isatty() else 10.0)
    for k in bar:
        obs, info = env.reset(seed=episode_seed(k))
        recorder = EpisodeRecorder(episode_seed(k), info, trace=k < plots)
        images = [env.render()] if k < video else None
        done = False
        while not done:
            action, _ = policy.predict(obs, deterministic=deterministic)
            obs, reward, terminated, truncated, info = env.step(action)
            recorder.add(reward, info, terminated, truncated)
            if images is not None:
                images.append(env.render())
            done = terminated or truncated
        episodes.append(recorder.finish())
        samples.append(recorder.samples)
        if images is not None or recorder.trace is not None:
            (out / "media").mkdir(parents=True, exist_ok=True)
        if images is not None:
            media.append(plotting.write_gif(images, out / "media" / f"episode{k}.gif", fps=env.metadata["render_fps"]))
        if recorder.trace is not None:
            name = f"{title}, test episode {k} ({info.get('time', 0):.0f} s)"
            road = env.unwrapped.backend.road_geometry()
            media.append(plotting.plot_trajectory(recorder.trace, road, out / "media" / f"episode{k}-trajectory.png", name))
            media.append(plotting.plot_series(recorder.trace, out / "media" / f"episode{k}-series.png", name))
        successes = sum(e.success for e in episodes)
        bar.set_postfix(success=f"{successes}/{len(episodes)}", collisions=sum(e.collided for e in episodes), refresh=False)
    return episodes, samples, media


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        evaluate(args)
    except SumoEnvError as exc:
        print(f"evaluate: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
