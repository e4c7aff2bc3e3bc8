"""Replay a model's test episodes and print the last steps of each: what it saw and did before it crashed.

    python -m tools.replay_episodes RUN --eval runs/eval/NAME/s0              # its collisions
    python -m tools.replay_episodes RUN --eval runs/eval/NAME/s0 --which timeouts --last 10

``--eval`` is an ``evaluate`` result folder of RUN (its ``eval.json`` lists each episode's seed and
outcome); every episode is replayed with the same seed and deterministic actions, so it is the
episode the evaluation scored (a replay whose outcome differs from the record is flagged). Per step:
the time, speed, throttle and steering, the frame's TTC (the backend's: the leader along the ego's
lanes, junction foes and the path corridor) after the step, the TTC the observation's context row
held when the action was chosen (extended observations: the straight-corridor path TTC; ``-``
without that row), the gap and speed of the car
ahead (:func:`sumo_env.frame.leader`), the distance from the scenario's centre (on the roundabout's
ring it is about the ring's radius) and the share of the route driven. Written as Markdown to stdout
or ``--out``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from agents.envs import make_env
from agents.evaluate import _load_run, load_model, run_episodes
from sumo_env.cli import run_cli
from sumo_env.errors import ConfigError
from sumo_env.observation import TTC_SCALE, has_context_row
from sumo_env.scenarios import load_scenario

WHICH = {
    "collisions": lambda r: r["collided"],
    "at-fault": lambda r: r["collided"] and r.get("at_fault_collision", True),
    "timeouts": lambda r: r["truncated"] and not r["collided"],
    "violations": lambda r: r.get("right_of_way_violations", 0) > 0,
    "all": lambda r: True,
}


def _number(value: float | None, digits: int = 2) -> str:
    if value is None:
        return "-"
    return "inf" if value == math.inf else f"{value:.{digits}f}"


def replay(run: Path, eval_dir: Path, which: str = "collisions", last: int = 6, limit: int = 20) -> str:
    """The Markdown report of the replayed episodes (module docstring)."""
    path = eval_dir / "eval.json"
    try:
        result = json.loads(path.read_text())
        records = result["episode_records"]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise ConfigError(f"{path}: not an evaluate result ({type(exc).__name__})") from exc
    model_path, config = _load_run(run, None)
    backend = result.get("backend", config.get("backend", "sumo"))
    scenario = load_scenario(result.get("scenario", config.get("scenario", "roundabout")))
    options = dict(config.get("env") or {})
    if result.get("demand_scale") is not None:  # the evaluation's demand, also where it set the run's own back to 1
        options["demand_scale"] = result["demand_scale"]
    chosen = [r for r in records if WHICH[which](r)][:limit]
    lines = [f"# {which} of {run} on {eval_dir} ({len(chosen)} of {len(records)} episodes)", ""]
    env = make_env(backend, scenario, options, safety_layer=bool(result.get("safety_layer", False)))
    try:
        model = load_model(model_path, config["algo"], env)
        context = has_context_row(env.unwrapped.config)
        centre = env.unwrapped.backend.reference_point
        steps: dict[int, list[tuple]] = {}
        episodes, _samples, _media = run_episodes(
            env,
            model,
            lambda k: chosen[k]["seed"],
            len(chosen),
            deterministic=True,
            progress=False,
            blocked=[],
            on_step=lambda k, obs, action, info: steps.setdefault(k, []).append((obs, action, info)),
        )
    finally:
        env.close()
    truncated = {e.seed: e.truncated for e in episodes}
    for k, record in enumerate(chosen):
        if k in steps:
            lines += _episode(steps[k], truncated[record["seed"]], record, context, centre, last)
        else:
            lines += [f"## seed {record['seed']}: its entry stayed blocked in the replay (**not the recorded episode**)", ""]
    return "\n".join(lines) + "\n"


def _episode(
    steps: list[tuple], truncated: bool, record: dict[str, Any], context: bool, centre: tuple[float, float], last: int
) -> list[str]:
    rows: list[str] = []
    violated_at: int | None = None
    for obs, action, info in steps:
        seen = float(obs[1][4]) * TTC_SCALE if context else None
        share = info["progress"] / info["route_length"] if info["route_length"] else 0.0
        radius = math.hypot(info["x"] - centre[0], info["y"] - centre[1])
        seen_text = "inf" if seen is not None and seen >= TTC_SCALE else _number(seen)
        rows.append(
            f"| {info['time']:.1f} | {info['speed']:.2f} | {float(action[0]):+.2f} | {float(action[1]):+.2f} | "
            f"{_number(info['ttc'])} | {seen_text} | {_number(info['leader_gap'], 1)} | {_number(info['leader_speed'], 1)} | "
            f"{radius:.1f} | {share:.0%} | |"
        )
        if info.get("right_of_way_violation") and violated_at is None:
            violated_at = len(rows) - 1
            rows[-1] = rows[-1][:-2] + f" **violation: a priority car {info['right_of_way_gap']:.1f} s away** |"
    if violated_at is not None and not info["collided"]:  # the steps up to the entry ahead of a priority car
        rows = rows[: violated_at + 2]
    outcome = "collision" if info["collided"] else "arrived" if info["arrived"] else "time-out" if truncated else "ended"
    fault = {True: " (at fault)", False: " (not at fault)"}.get(info.get("collision_at_fault"), "")
    same = info["collided"] == record["collided"] and abs(info["time"] - record["time"]) < 1e-6
    head = (
        f"## seed {record['seed']}: {record.get('entry', '?')} -> {record.get('exit', '?')}, {outcome}{fault} at "
        f"{info['time']:.1f} s" + ("" if same else " (**the replay differs from the recorded episode**)")
    )
    table = [
        "| t (s) | speed (m/s) | throttle | steering | frame TTC (s) | TTC it saw (s) | gap ahead (m) | its speed |"
        " from centre (m) | route | |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    return [head, "", *table, *rows[-last:], ""]


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m tools.replay_episodes", description=__doc__.split("\n")[0])
    p.add_argument("run", type=Path, help="a run folder (or a model folder: config.yaml + model.zip)")
    p.add_argument("--eval", type=Path, required=True, help="an evaluate result folder of it (holding eval.json)")
    p.add_argument("--which", choices=tuple(WHICH), default="collisions", help="which episodes (default collisions)")
    p.add_argument("--last", type=int, default=6, help="steps shown before each episode's end (default 6)")
    p.add_argument("--limit", type=int, default=20, help="episodes replayed at most (default 20)")
    p.add_argument("--out", type=Path, help="write the Markdown here instead of stdout")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return run_cli("replay_episodes", lambda: _main(args))


def _main(args: argparse.Namespace) -> int:
    if not 1 <= args.last <= 10_000 or not 1 <= args.limit <= 10_000:
        raise ConfigError(f"--last and --limit must be in [1, 10000], got {args.last}, {args.limit}")
    text = replay(args.run, args.eval, args.which, args.last, args.limit)
    if args.out is None:
        sys.stdout.write(text)
    else:
        from agents.atomic import write_text

        write_text(args.out, text)
        print(f"written: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
