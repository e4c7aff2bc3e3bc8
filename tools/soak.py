"""Soak test: memory and open file descriptors over many resets (docs/reliability.md).

Usage::

    python -m tools.soak --backend sumo --resets 10000
    python -m tools.soak --backend highway --resets 2000
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import time

import numpy as np

from agents.envs import make_env


def rss_mib() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def open_fds() -> int:
    return len(os.listdir("/proc/self/fd"))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.soak", description=__doc__.splitlines()[0])
    p.add_argument("--backend", default="sumo", help="simulator (default sumo)")
    p.add_argument("--scenario", default="roundabout", help="scenario (default roundabout)")
    p.add_argument("--resets", type=int, default=10_000, help="resets to run, watching memory and fds (default 10000)")
    p.add_argument("--steps", type=int, default=2, help="env steps after each reset")
    args = p.parse_args(argv)
    env = make_env(args.backend, args.scenario)
    action = np.zeros(2, dtype=np.float32)
    started = time.time()
    try:
        env.reset(seed=0)
        first = (rss_mib(), open_fds())
        rows = []
        for k in range(1, args.resets + 1):
            env.reset()
            for _ in range(args.steps):
                _, _, terminated, truncated, _ = env.step(action)
                if terminated or truncated:
                    break
            if k % max(1, args.resets // 5) == 0:
                rows.append((k, rss_mib(), open_fds()))
                print(f"reset {k}: {rows[-1][1]:.0f} MiB resident, {rows[-1][2]} open fds", flush=True)
    finally:
        env.close()
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(
        f"{args.backend} {args.scenario}: {args.resets} resets in {time.time() - started:.0f} s; resident memory "
        f"{first[0]:.0f} -> {rows[-1][1]:.0f} MiB (peak {peak:.0f}), open fds {first[1]} -> {rows[-1][2]}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
