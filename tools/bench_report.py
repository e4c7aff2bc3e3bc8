"""docs/benchmarks.md from a bench.json (``python -m tools.bench --json bench.json``): the table with the date,
machine and versions it was measured on, so no figure lives in prose.

Usage::

    python -m tools.bench --json bench.json && python -m tools.bench_report bench.json --out docs/benchmarks.md
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from tools.bench import table

NOTES = """\
## How to read it

* Every ratio is measured side by side in the same run (repeats interleaved, the ratio the
  median of per-repeat ratios): the machine's speed moves from minute to minute on a shared
  VM, ratios carry over, absolute rates do not.
* **env / raw libsumo**: the env's own work per step (frame, observation, reward, info) beside
  SUMO's `simulationStep` on the same traffic; at one simulation step per env step the fixed
  per-step work weighs more.
* **Resets** restore a saved traffic state (a few ms); a seeded reset restarts SUMO and warms
  the traffic up.
* **highway backend / stock highway-env**: `roundabout-v0` with its continuous action at the
  same simulation and policy frequencies (patched only where it crashes); the highway backend
  skips highway-env's pandas observation and searches lanes through a bounding-box index, and
  its drivers look ahead along their route and give way at entries (`docs/backends.md`).
* **Vector envs and rollout collection**: against **the ceiling**, the same work in two
  independent processes pinned to a CPU each, nothing shared: what two CPUs give at best here.
  PPO and TRPO collect each rollout in all envs at once (`agents.vecenv.ParallelRollouts`).
* **PPO training** is measured the way `train` runs it (HybridVecEnv with parallel rollouts and
  the numpy policy copy, for one env too), beside SB3's stock PPO on the bare env and the env
  alone with random actions in the same repeats (the denominator of "/ the env alone"; random
  actions end episodes often, so this env figure is below "env step via libsumo", which the
  scripted lane follower drives). PPO's update runs in the training process between rollouts,
  so with 2 envs the update's share grows: a larger minibatch (teacher.yml's 256) scales better.
* **Rendering off costs nothing**: `render_mode="rgb_array"` without `render()` calls runs at
  about the rate of `render_mode=None`.
* **K slots** (`train --egos K`, `docs/many-vehicles.md`): K automated vehicles in one SUMO
  simulation against the single-ego env, random actions (resets included) and PPO (timed after
  one rollout, so the first warm-up of K network copies is outside). Shared slots move fewer
  vehicles per AV (faster, a different task); tiled copies move the single-ego task's vehicles
  for each AV, so SUMO's share of a transition stays and the gain is small.
"""


def report(data: dict) -> str:
    meta, results = data["meta"], data["results"]
    versions = ", ".join(f"{k} {v}" for k, v in meta["versions"].items() if v)
    head = [
        "# Benchmarks",
        "",
        f"Measured {meta['date']} on {meta['machine']}, Python {meta['python']}; {versions}.",
        f"Scenario `{meta['scenario']}`, {meta['steps']} steps a timed run, median of {meta['repeats']} repeats.",
        "Reproduce: `python -m tools.bench --json bench.json && python -m tools.bench_report bench.json` (`make bench`).",
        "",
    ]
    benches = set(meta["benches"]) if "benches" in meta else None  # a bench.json of before 2026-12-22: as measured
    return "\n".join(head) + table(results, benches) + "\n\n" + NOTES


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.bench_report", description=__doc__.splitlines()[0])
    p.add_argument("json", type=Path, help="bench.json written by python -m tools.bench --json")
    p.add_argument("--out", type=Path, default=Path("docs/benchmarks.md"), help="markdown to write (default docs/benchmarks.md)")
    args = p.parse_args(argv)
    data = json.loads(args.json.read_text())
    if "meta" not in data or "results" not in data:
        print(f"bench_report: {args.json} is not a bench.json of this version (no meta/results)", file=sys.stderr)
        return 2
    args.out.write_text(report(data))
    print(f"written: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
