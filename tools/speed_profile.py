"""Where along the route a driver loses its efficiency: speed, speed limit and eq. 4-5 by route share.

    python -m tools.speed_profile "map-limit=controller:map-limit" "TRPO seed 1=runs/W-trpo-steer-s1" \\
        --episodes 30 --out docs/images/speed-profile.png

Each driver (a run or model folder, or ``controller:NAME`` for a scripted one) drives the same
``--episodes`` episodes of the validation split (``--split test`` for the test seeds), deterministic
actions; every step is binned by the share of the route driven before it. Per bin: the steps a
driver spends there per episode, its mean speed, the mean speed limit of its lanes, and the mean of
the paper's efficiency term (the driving score's efficiency is the episode mean of that term, so a
bin's loss weighs by the time spent in it). Per driver, over all its steps: the share of steps above the
lane's limit (by more than ``OVER_LIMIT_TOLERANCE``, where eq. 5 pays less than 1), the mean step-to-step change
of each action dimension (the policy's output clipped to [-1, 1], within episodes) and the mean comfort term
(eq. 8, which reads the throttle commanded). Written as Markdown tables (stdout or ``--md``) and, with ``--out``,
a plot of speed against the limit and of efficiency, by route share.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from agents import seeds
from agents.envs import make_env
from agents.evaluate import _load_run, load_model, run_episodes
from sumo_env.cli import run_cli
from sumo_env.controllers import CONTROLLERS, env_options_for, make_controller
from sumo_env.errors import ConfigError
from sumo_env.scenarios import load_scenario

CONTROLLER_PREFIX = "controller:"
MAX_EPISODES = 1_000
MAX_BINS = 50
#: A step counts as over its lane's limit above the limit plus this (m/s): SUMO's speeds carry rounding noise.
OVER_LIMIT_TOLERANCE = 0.1


@dataclass
class Profile:
    """One driver's steps binned by route share: per bin, lists of (speed, speed limit, efficiency)."""

    label: str
    bins: int
    episodes: int = 0
    steps: list[list[tuple[float, float, float]]] = field(default_factory=list)
    #: Per step, in order: the step-to-step change of (throttle, steering) of the policy's clipped output (0 at an
    #: episode's first step is not recorded), and the comfort term.
    changes: list[tuple[float, float]] = field(default_factory=list)
    comfort: list[float] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.steps = [[] for _ in range(self.bins)]

    def add(self, share: float, speed: float, limit: float, efficiency: float) -> None:
        k = min(self.bins - 1, max(0, int(share * self.bins)))
        self.steps[k].append((speed, limit, efficiency))

    def rows(self) -> list[dict[str, float]]:
        """Per bin: its start share, steps per episode, mean speed, mean limit, mean efficiency (nan where empty)."""
        out = []
        for k, cell in enumerate(self.steps):
            values = np.array(cell, dtype=float).reshape(-1, 3)
            mean = values.mean(axis=0) if len(values) else np.full(3, np.nan)
            out.append(
                {
                    "share": k / self.bins,
                    "steps": len(values) / max(1, self.episodes),
                    "speed": float(mean[0]),
                    "limit": float(mean[1]),
                    "efficiency": float(mean[2]),
                }
            )
        return out

    def summary(self) -> dict[str, float]:
        """Over every step: the efficiency, the share above the lane's limit, the mean |change| of the throttle and
        of the steering a step, the mean comfort term (nan where there is no step)."""
        values = np.array([step for cell in self.steps for step in cell], dtype=float).reshape(-1, 3)
        changes = np.array(self.changes, dtype=float).reshape(-1, 2)
        with np.errstate(invalid="ignore"):
            return {
                "efficiency": self.efficiency(),
                "over_limit": float(np.mean(values[:, 0] > values[:, 1] + OVER_LIMIT_TOLERANCE)) if len(values) else np.nan,
                "throttle_change": float(changes[:, 0].mean()) if len(changes) else np.nan,
                "steering_change": float(changes[:, 1].mean()) if len(changes) else np.nan,
                "comfort": float(np.mean(self.comfort)) if self.comfort else np.nan,
            }

    def efficiency(self) -> float:
        """The mean efficiency over every step (the time-weighted mean the score's efficiency is built from)."""
        values = [e for cell in self.steps for _s, _l, e in cell]
        return float(np.mean(values)) if values else float("nan")


def parse_driver(text: str) -> tuple[str, str]:
    """``LABEL=SPEC`` -> (label, spec); SPEC is a run folder or ``controller:NAME``."""
    label, sep, spec = text.partition("=")
    if not sep or not label.strip() or not spec.strip():
        raise ConfigError(f"driver {text!r}: expected LABEL=RUN_DIR or LABEL=controller:NAME")
    spec = spec.strip()
    if spec.startswith(CONTROLLER_PREFIX) and spec[len(CONTROLLER_PREFIX) :] not in CONTROLLERS:
        raise ConfigError(f"driver {text!r}: unknown controller; known: {', '.join(CONTROLLERS)}")
    return label.strip(), spec


def profile(
    label: str,
    spec: str,
    episodes: int,
    split: str,
    family: int,
    bins: int,
    scenario: str | None = None,
    backend: str = "sumo",
) -> Profile:
    """Drive ``episodes`` episodes of ``split`` / ``family`` with the driver ``spec`` and bin its steps (``backend``:
    a scripted driver's; a run drives on its own)."""
    if spec.startswith(CONTROLLER_PREFIX):
        name = spec[len(CONTROLLER_PREFIX) :]
        options, config = env_options_for(name), None
        where = load_scenario(scenario or "roundabout")
    else:
        model_path, config = _load_run(Path(spec), None)
        backend, options = config.get("backend", "sumo"), dict(config.get("env") or {})
        where = load_scenario(scenario or config.get("scenario", "roundabout"))
    result = Profile(label, bins)
    env = make_env(backend, where, options, safety_layer=bool(config and config.get("safety_layer", False)))
    try:
        policy = make_controller(name, env) if config is None else load_model(model_path, config["algo"], env)

        previous: list[tuple[int, np.ndarray]] = []  # (episode, output) of the step before, once there is one

        def on_step(k: int, _obs: Any, action: Any, info: dict[str, Any]) -> None:
            share = info["progress"] / info["route_length"] if info["route_length"] else 0.0
            result.add(share, float(info["speed"]), float(info["speed_limit"]), float(info["rewards"]["efficient"]))
            output = np.clip(np.asarray(action, dtype=float).reshape(-1)[:2], -1.0, 1.0)
            if previous and previous[0][0] == k:
                change = np.abs(output - previous[0][1])
                result.changes.append((float(change[0]), float(change[1])))
            previous[:] = [(k, output)]
            result.comfort.append(float(info["rewards"]["comfort"]))

        done, _samples, _media = run_episodes(
            env,
            policy,
            lambda k: seeds.episode_seed(split, family, k),
            episodes,
            deterministic=True,
            progress=False,
            blocked=[],
            on_step=on_step,
        )
        result.episodes = len(done)
    finally:
        env.close()
    return result


def markdown(profiles: list[Profile]) -> str:
    lines = ["| driver | route share | steps / episode | speed (m/s) | limit (m/s) | efficiency |", "|---|---|---|---|---|---|"]
    for p in profiles:
        for row in p.rows():
            lines.append(
                f"| {p.label} | {row['share']:.2f} | {row['steps']:.1f} | {row['speed']:.2f} | {row['limit']:.2f} | "
                f"{row['efficiency']:.2f} |"
            )
        lines.append(f"| {p.label} | all ({p.episodes} episodes) | | | | **{p.efficiency():.3f}** |")
    lines += [
        "",
        "| driver | episodes | efficiency | steps over the lane's limit | mean throttle change a step | "
        "mean steering change a step | comfort term |",
        "|---|---|---|---|---|---|---|",
    ]
    for p in profiles:
        s = p.summary()
        lines.append(
            f"| {p.label} | {p.episodes} | {s['efficiency']:.3f} | {s['over_limit']:.1%} | {s['throttle_change']:.3f} | "
            f"{s['steering_change']:.3f} | {s['comfort']:.3f} |"
        )
    return "\n".join(lines) + "\n"


def plot(profiles: list[Profile], out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from agents.atomic import write_with

    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5.0))
    x = [(k + 0.5) / profiles[0].bins for k in range(profiles[0].bins)]
    limits = np.array([[r["limit"] for r in p.rows()] for p in profiles])
    with np.errstate(invalid="ignore"):
        mean_limit = [float(np.nanmean(col)) if not np.isnan(col).all() else np.nan for col in limits.T]
    left.plot(x, mean_limit, linestyle=":", color="grey", label="speed limit of the lanes driven (mean over drivers)")
    for p in profiles:
        rows = p.rows()
        left.plot(x, [r["speed"] for r in rows], marker="o", label=p.label)
        right.plot(x, [r["efficiency"] for r in rows], marker="o", label=f"{p.label} (all steps {p.efficiency():.3f})")
    left.set(xlabel="share of the route driven", ylabel="mean speed (m/s)", title="speed against the limit")
    right.set(xlabel="share of the route driven", ylabel="efficiency (eq. 4-5)", ylim=(0, 1.05), title="efficiency")
    for ax in (left, right):  # below the axes: inside, a legend hides some driver's points wherever it goes
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    for ax in (left, right):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    write_with(out, lambda tmp: fig.savefig(tmp, format="png", dpi=110))
    plt.close(fig)
    return out


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m tools.speed_profile", description=__doc__.split("\n")[0])
    p.add_argument("drivers", nargs="+", metavar="LABEL=SPEC", help="a run folder, or controller:NAME")
    p.add_argument("--episodes", type=int, default=30, help="episodes per driver (default 30)")
    p.add_argument("--split", choices=seeds.SPLITS, default="validation", help="seed split (default validation)")
    p.add_argument("--family", type=int, default=0, help="seed family (default 0)")
    p.add_argument("--bins", type=int, default=10, help="route-share bins (default 10)")
    p.add_argument("--scenario", help="default: each run's own, roundabout for a controller")
    p.add_argument("--backend", choices=("sumo", "highway"), default="sumo", help="a controller's simulator (default sumo)")
    p.add_argument("--out", type=Path, help="PNG of the profiles")
    p.add_argument("--md", type=Path, help="write the Markdown table here instead of stdout")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return run_cli("speed_profile", lambda: _main(args))


def _main(args: argparse.Namespace) -> int:
    if not 1 <= args.episodes <= MAX_EPISODES:
        raise ConfigError(f"--episodes must be in [1, {MAX_EPISODES}], got {args.episodes}")
    if not 1 <= args.bins <= MAX_BINS:
        raise ConfigError(f"--bins must be in [1, {MAX_BINS}], got {args.bins}")
    seeds.check_run_seed(args.family, "--family")
    drivers = [parse_driver(text) for text in args.drivers]
    profiles = [
        profile(label, spec, args.episodes, args.split, args.family, args.bins, args.scenario, args.backend)
        for label, spec in drivers
    ]
    text = markdown(profiles)
    if args.md is None:
        sys.stdout.write(text)
    else:
        from agents.atomic import write_text

        write_text(args.md, text)
        print(f"written: {args.md}")
    if args.out is not None:
        print(f"written: {plot(profiles, args.out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
