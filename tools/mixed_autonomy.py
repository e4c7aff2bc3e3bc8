"""Mixed autonomy: a driver (a trained model or a scripted controller) in a share of the vehicles of one SUMO roundabout.

For each AV share of the demand (default 0%, 10%, 25%, 50%, 100%), the human demand is scaled by ``1 - share``
and ``K`` automated vehicles (AVs) drive among the humans (:class:`sumo_env.multi.MultiEgoSim` slots: an AV that
arrives, crashes or times out leaves and a new one enters), with ``K`` chosen so that the AVs' inflow is about
``share`` of the scenario's demand: ``K = round(share x demand x T / 3600)``, ``T`` the humans' mean travel time
measured at share 0 (run first when asked for; else the free-flow crossing time of the AV routes, route length over
the limits, plus :data:`ENTRY_SECONDS`). The share reached is measured and reported beside the target. After the
warm-up, ``--seconds`` of simulated traffic are measured: throughput (vehicles per hour arriving), mean travel
time and speed of the humans and of the AVs, and collisions per 1,000 vehicle-km split AV-AV / AV-human /
human-human. Deterministic actions; each share with the same ``--seed``.

Writes ``<out>/mixed_autonomy.json``, ``.md`` and ``.png``.

Usage::

    python -m tools.mixed_autonomy models/roundabout-sumo-ppo-scratch --seconds 900 --out docs/mixed
    python -m tools.mixed_autonomy --controller map-limit --seconds 900 --out results/mixed-map-limit
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from agents.atomic import write_text, write_with
from sumo_env.cli import run_cli
from sumo_env.errors import ConfigError

SHARES = (0.0, 0.1, 0.25, 0.5, 1.0)
#: Seconds added to a route's free-flow time for entering (a gap, the give-way line): the crossing time estimate.
ENTRY_SECONDS = 5.0
#: The most simulated seconds one share may run.
MAX_SECONDS = 36_000.0


class _Driver:
    """Actions for the running slots: a model's (one batched forward) or a scripted controller per slot."""

    def __init__(self, model: Any = None, controller: str | None = None, config: Any = None):
        self.model, self.controller, self.config = model, controller, config
        self._controllers: dict[str, Any] = {}

    def actions(self, sim: Any, obs: dict[int, np.ndarray]) -> dict[int, np.ndarray]:
        if not obs:
            return {}
        if self.model is not None:
            slots = sorted(obs)
            batch, _ = self.model.predict(np.stack([obs[i] for i in slots]), deterministic=True)
            return {i: batch[k] for k, i in enumerate(slots)}
        from agents.slots import SlotView
        from sumo_env.controllers import make_controller

        out = {}
        for i, o in obs.items():
            vid = sim.slots[i].vid
            if vid not in self._controllers:  # one controller per vehicle: its state is that car's
                self._controllers[vid] = make_controller(self.controller, SlotView(sim, i))
            out[i] = np.asarray(self._controllers[vid].predict(o, deterministic=True)[0], dtype=np.float32)
        return out


def avs_for(share: float, demand: float, crossing: float) -> int:
    """Slots whose inflow is about ``share`` of ``demand`` (vehicles per hour) at ``crossing`` seconds a trip."""
    if share <= 0:
        return 0
    return max(1, round(share * demand * crossing / 3600.0))


def demand_of(scenario: str, env_options: dict[str, Any]) -> tuple[float, float]:
    """(the scenario's human demand in vehicles per hour, the free-flow crossing time of its AV routes plus
    :data:`ENTRY_SECONDS`): read once from the network, before any share runs."""
    from sumo_env.multi import MultiEgoSim

    with MultiEgoSim(0, scenario=scenario, **env_options) as probe:
        if probe.scenario.routes is not None:
            raise ConfigError(f"scenario {probe.scenario.name} brings its own route file: its demand cannot be shared out")
        network = probe.backend.network
        demand = probe.scenario.traffic.vehicles_per_hour * probe.config.demand_scale * len(network.od_pairs)
        routes = [sum(network.edge_length(e) for e in network.route(a, b)) for a, b in probe.backend.ego_pairs]
        limit = float(np.mean([lane.getSpeed() for edge in network.net.getEdges() for lane in edge.getLanes()]))
    return demand, float(np.mean(routes)) / limit + ENTRY_SECONDS


def run_share(
    share: float,
    driver: _Driver,
    scenario: str,
    env_options: dict[str, Any],
    seconds: float,
    seed: int,
    demand: float,
    crossing: float,
) -> dict[str, Any]:
    """One share's figures (module docstring): ``demand`` vehicles per hour in all, AV fleets sized at ``crossing``
    seconds a trip."""
    from sumo_env.multi import MultiEgoSim

    base = float(env_options.get("demand_scale", 1.0))
    egos = avs_for(share, demand, crossing)
    options = {**env_options, "demand_scale": base * (1.0 - share)}
    started = time.perf_counter()
    with MultiEgoSim(egos, scenario=scenario, **options) as sim:
        obs = {i: s.obs for i, s in sim.reset(seed=seed).items()}
        meter = sim.backend.start_meter()
        for _ in range(round(seconds / sim.config.control_period)):
            steps, starts = sim.step(driver.actions(sim, {i: obs[i] for i in sim.running}))
            for i, step in steps.items():
                obs[i] = step.obs
            for i, start in starts.items():
                obs[i] = start.obs
    return {**_figures(share, egos, meter, seconds, time.perf_counter() - started), "crossing_s": crossing}


def _figures(share: float, egos: int, meter: Any, seconds: float, wall: float) -> dict[str, Any]:
    hours = seconds / 3600.0
    km = (meter.metres["av"] + meter.metres["human"]) / 1000.0
    entered = meter.entered["av"] + meter.entered["human"]
    out: dict[str, Any] = {
        "share_target": share,
        "avs": egos,
        "share_reached": meter.entered["av"] / entered if entered else 0.0,
        "throughput_per_hour": (len(meter.travel["av"]) + len(meter.travel["human"])) / hours,
        "vehicle_km": km,
        "wall_s": wall,
    }
    for kind in ("human", "av"):
        trips = meter.travel[kind]
        out[f"{kind}_trips"] = len(trips)
        out[f"{kind}_travel_time_s"] = float(np.mean(trips)) if trips else None
        out[f"{kind}_speed_m_s"] = meter.metres[kind] / meter.seconds[kind] if meter.seconds[kind] else None
    for pair, count in meter.collisions.items():
        out[f"collisions_{pair.replace('-', '_')}"] = count
        out[f"collisions_{pair.replace('-', '_')}_per_1000_km"] = 1000.0 * count / km if km else 0.0
    return out


COLUMNS = (
    ("AV share (target)", "share_target", "{:.0%}"),
    ("AVs", "avs", "{}"),
    ("AV share reached", "share_reached", "{:.0%}"),
    ("throughput, veh/h", "throughput_per_hour", "{:.0f}"),
    ("human travel time, s", "human_travel_time_s", "{:.1f}"),
    ("human speed, m/s", "human_speed_m_s", "{:.2f}"),
    ("AV travel time, s", "av_travel_time_s", "{:.1f}"),
    ("AV speed, m/s", "av_speed_m_s", "{:.2f}"),
    ("collisions AV-AV / AV-human / human-human", None, None),
    ("per 1,000 veh-km (all)", None, None),
)


def table(rows: list[dict[str, Any]]) -> str:
    lines = ["| " + " | ".join(c[0] for c in COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for row in rows:
        cells = []
        for _label, key, fmt in COLUMNS[:-2]:
            value = row[key]
            cells.append("-" if value is None else fmt.format(value))
        cells.append(f"{row['collisions_av_av']} / {row['collisions_av_human']} / {row['collisions_human_human']}")
        total = row["collisions_av_av"] + row["collisions_av_human"] + row["collisions_human_human"]
        cells.append(f"{1000.0 * total / row['vehicle_km']:.1f}" if row["vehicle_km"] else "-")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def plot(rows: list[dict[str, Any]], out: Path, title: str) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    shares = [100 * r["share_target"] for r in rows]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    axes[0].plot(shares, [r["throughput_per_hour"] for r in rows], "o-")
    axes[0].set(xlabel="AV share of the demand, %", ylabel="throughput, vehicles/h")
    for kind, style in (("human", "o-"), ("av", "s--")):
        axes[1].plot(
            shares,
            [r[f"{kind}_travel_time_s"] if r[f"{kind}_travel_time_s"] is not None else np.nan for r in rows],
            style,
            label=kind.upper() if kind == "av" else "humans",
        )
    axes[1].set(xlabel="AV share of the demand, %", ylabel="mean travel time, s")
    axes[1].legend()
    bottom = np.zeros(len(rows))
    for pair in ("av_av", "av_human", "human_human"):
        values = np.array([1000.0 * r[f"collisions_{pair}"] / r["vehicle_km"] if r["vehicle_km"] else 0.0 for r in rows])
        axes[2].bar(shares, values, width=4, bottom=bottom, label=pair.replace("_", "-").upper().replace("HUMAN", "human"))
        bottom += values
    axes[2].set(xlabel="AV share of the demand, %", ylabel="collisions per 1,000 veh-km")
    axes[2].legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    write_with(out, lambda tmp: fig.savefig(tmp, format="png", dpi=110))
    plt.close(fig)
    return out


def _driver(args: argparse.Namespace) -> tuple[_Driver, dict[str, Any], str]:
    """(the driver, the env options it drives with, its label)."""
    from sumo_env.controllers import CONTROLLERS, env_options_for, is_privileged

    if (args.model is None) == (args.controller is None):
        raise ConfigError("give a model (run folder or zip) or --controller, one of them")
    if args.controller is not None:
        if args.controller not in CONTROLLERS:
            raise ConfigError(f"unknown controller {args.controller!r}; known: {', '.join(CONTROLLERS)}")
        if is_privileged(args.controller) or env_options_for(args.controller).get("autopilot"):
            raise ConfigError(f"controller {args.controller!r} is privileged (it reads the simulator): not in this study")
        return _Driver(controller=args.controller), env_options_for(args.controller), args.controller
    from agents import evaluate
    from sumo_env.config import PRIVILEGED_OPTIONS

    model_path, config = evaluate._load_run(args.model, None)
    options = dict(config.get("env", {}))
    if config.get("safety_layer") or any(options.get(k, v) != v for k, v in PRIVILEGED_OPTIONS.items()):
        raise ConfigError(f"{args.model}: a model that needs the safety layer or a privileged option: not in this study")
    from sumo_env.multi import MultiEgoSim

    with MultiEgoSim(0, scenario=args.scenario, **options) as sim:
        model = evaluate.load_model(model_path, config["algo"], sim)
    return _Driver(model=model), options, f"{config['algo'].upper()} ({args.model})"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.mixed_autonomy", description=__doc__.splitlines()[0])
    p.add_argument("model", nargs="?", type=Path, help="a run folder or model zip (or give --controller)")
    p.add_argument("--controller", help="a scripted controller instead of a model (e.g. map-limit)")
    p.add_argument("--scenario", default="roundabout", help="scenario (default roundabout)")
    p.add_argument("--shares", type=float, nargs="+", default=list(SHARES), help="AV shares of the demand, 0..1")
    p.add_argument("--seconds", type=float, default=900.0, help="simulated seconds measured per share (default 900)")
    p.add_argument("--seed", type=int, default=0, help="simulation seed of every share (default 0)")
    p.add_argument("--out", type=Path, required=True, help="folder for mixed_autonomy.json, .md and .png")
    args = p.parse_args(argv)
    return run_cli("mixed_autonomy", lambda: _main(args), interrupted="nothing was written")


def _main(args: argparse.Namespace) -> None:
    if not all(0.0 <= s <= 1.0 for s in args.shares) or len(set(args.shares)) != len(args.shares):
        raise ConfigError(f"--shares must be distinct values in [0, 1], got {args.shares}")
    if not 0 < args.seconds <= MAX_SECONDS:
        raise ConfigError(f"--seconds must be in (0, {MAX_SECONDS:g}], got {args.seconds}")
    if args.seed < 0:
        raise ConfigError(f"--seed must be >= 0, got {args.seed}")
    if args.out.exists() and not args.out.is_dir():
        raise ConfigError(f"--out {args.out} is a file")
    driver, options, label = _driver(args)
    rows: list[dict[str, Any]] = []
    demand, crossing = demand_of(args.scenario, options)
    for share in sorted(args.shares):
        row = run_share(share, driver, args.scenario, options, args.seconds, args.seed, demand, crossing)
        if share == 0 and row["human_travel_time_s"]:  # the humans' own crossing time sizes the AV fleets
            crossing = row["human_travel_time_s"]
        rows.append(row)
        print(
            f"share {share:.0%}: {row['avs']} AVs, reached {row['share_reached']:.0%}, "
            f"{row['throughput_per_hour']:.0f} veh/h ({row['wall_s']:.0f} s)",
            flush=True,
        )
    meta = {
        "driver": label,
        "scenario": args.scenario,
        "seconds": args.seconds,
        "seed": args.seed,
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
    }
    args.out.mkdir(parents=True, exist_ok=True)
    write_text(args.out / "mixed_autonomy.json", json.dumps({"meta": meta, "rows": rows}, indent=2) + "\n")
    title = f"{label} in a share of the vehicles, {args.scenario}, {args.seconds:g} s per share, seed {args.seed}"
    write_text(args.out / "mixed_autonomy.md", f"# Mixed autonomy: {title}\n\n{table(rows)}\n")
    plot(rows, args.out / "mixed_autonomy.png", title)
    print(table(rows))
    print(f"written: {args.out}/mixed_autonomy.json, .md, .png")


if __name__ == "__main__":
    sys.exit(main())
