"""The project's benchmark: simulation and env speed, measured side by side in one run.

Figures (each the median of ``--repeats`` runs, on the same scenario and traffic):

* raw libsumo ``simulationStep`` rate (SUMO stepping the same traffic, ego under SUMO's
  own control, nothing read),
* the env's rate in simulation steps per second, driven by the scripted lane follower,
  resets excluded: at the default control period (0.5 s = 5 simulation steps per env
  step) and in the strict case of one simulation step per env step,
* their ratios to the raw rate (target >= 0.8 at the default control period),
* median ``reset()`` time without a seed (restore a saved traffic state, insert the ego;
  target < 10 ms) and with a seed (restart SUMO and warm up).

Prints a table; ``--json PATH`` also writes the figures.

Usage::

    python tools/bench.py --scenario roundabout --steps 2000 --repeats 5 --json bench.json
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import gymnasium as gym

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import sumo_env  # noqa: E402
from sumo_env.controllers import LaneFollower  # noqa: E402


def _episode_rates(env: gym.Env, controller: LaneFollower, seeds: list[int], steps: int) -> tuple[float, float]:
    """(raw simulationStep rate, env simulated-step rate), alternating on the same seeds.

    Raw: after ``reset(seed)`` SUMO alone steps the same traffic with the ego inserted and
    driven by SUMO's own model until it arrives. Env: after the same ``reset(seed)`` the
    lane follower drives through ``env.step``; only the time inside ``env.step`` counts,
    and each env step counts as ``substeps`` simulation steps.
    """
    base = env.unwrapped
    substeps = base.config.substeps
    raw_rates, env_rates = [], []
    for seed in seeds:
        env.reset(seed=seed)
        sim = base.backend._sim  # the benchmark alone reaches into the backend, to time SUMO bare
        n, t0 = 0, time.perf_counter()
        while n < steps and "ego" in sim.vehicle.getIDList():
            sim.simulationStep()
            n += 1
        raw_rates.append(n / (time.perf_counter() - t0))
        obs, _ = env.reset(seed=seed)
        n, busy = 0, 0.0
        while n * substeps < steps:
            action, _ = controller.predict(obs)
            t0 = time.perf_counter()
            obs, _, terminated, truncated, _ = env.step(action)
            busy += time.perf_counter() - t0
            n += 1
            if terminated or truncated:
                obs, _ = env.reset()
        env_rates.append(n * substeps / busy)
    return statistics.median(raw_rates), statistics.median(env_rates)


def bench_sumo(scenario: str, steps: int, repeats: int, resets: int) -> dict[str, float]:
    """Raw libsumo vs env step rates and reset times; one libsumo env at a time."""
    seeds = list(range(repeats))
    results: dict[str, float] = {}
    for label, period in (("default", None), ("strict", 0.1)):
        options = {} if period is None else {"control_period": period}
        env = gym.make(sumo_env.ENV_ID, scenario=scenario, disable_env_checker=True, **options)
        controller = LaneFollower(env.unwrapped.config)
        raw, stepped = _episode_rates(env, controller, seeds, steps)
        results[f"raw_libsumo_steps_per_s_{label}"] = raw
        results[f"env_sim_steps_per_s_{label}"] = stepped
        results[f"env_to_raw_ratio_{label}"] = stepped / raw
        if label == "default":
            results["control_period_default_s"] = env.unwrapped.config.control_period
            reset_times = []
            for _ in range(resets):
                t0 = time.perf_counter()
                env.reset()
                reset_times.append(time.perf_counter() - t0)
            seeded = []
            for s in range(max(3, resets // 10)):
                t0 = time.perf_counter()
                env.reset(seed=1000 + s)
                seeded.append(time.perf_counter() - t0)
            results["reset_ms_median"] = 1000 * statistics.median(reset_times)
            results["seeded_reset_ms_median"] = 1000 * statistics.median(seeded)
        env.close()
    return results


ROWS = [
    ("raw libsumo simulationStep (ego inserted)", "raw_libsumo_steps_per_s_default", "steps/s", ""),
    ("env, default control period 0.5 s", "env_sim_steps_per_s_default", "sim steps/s", ""),
    ("env / raw, default control period", "env_to_raw_ratio_default", "ratio", ">= 0.8"),
    ("raw libsumo simulationStep (same, 2nd run)", "raw_libsumo_steps_per_s_strict", "steps/s", ""),
    ("env, control period 0.1 s (1 sim step per env step)", "env_sim_steps_per_s_strict", "sim steps/s", ""),
    ("env / raw, 1 sim step per env step", "env_to_raw_ratio_strict", "ratio", ""),
    ("reset (restore state + insert ego)", "reset_ms_median", "ms", "< 10"),
    ("seeded reset (restart SUMO + warm-up)", "seeded_reset_ms_median", "ms", ""),
]


def table(results: dict[str, float]) -> str:
    lines = ["| figure | value | unit | target |", "|---|---|---|---|"]
    for label, key, unit, target in ROWS:
        if key in results:
            value = results[key]
            text = f"{value:.2f}" if abs(value) < 100 else f"{value:.0f}"
            lines.append(f"| {label} | {text} | {unit} | {target} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Benchmark the SUMO backend and the env.")
    parser.add_argument("--scenario", default="roundabout")
    parser.add_argument("--steps", type=int, default=2000, help="steps per timed run")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--resets", type=int, default=50)
    parser.add_argument("--json", type=Path, help="also write the figures here")
    args = parser.parse_args(argv)
    results: dict[str, Any] = bench_sumo(args.scenario, args.steps, args.repeats, args.resets)
    print(f"scenario {args.scenario}, {args.steps} steps x {args.repeats} repeats, {platform.processor() or platform.machine()}")
    print(table(results))
    if args.json:
        meta = {"scenario": args.scenario, "steps": args.steps, "repeats": args.repeats, "python": platform.python_version()}
        args.json.write_text(json.dumps({**meta, **results}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
