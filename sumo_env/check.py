"""Check a scenario (a name, a folder, a scenario.toml or any .net.xml, e.g. drawn in netedit).

Prints what the toolkit finds from the network's structure alone (never from edge names):
each roundabout's ring, radius, lanes and speed limits, its entries and exits with their
lengths and speed limits, the ego's routes and the human demand; or a one-line error
(a file that does not parse, no roundabout, an entry with no route to any exit, a vehicle
type the sublane model refuses) and exit status 2.

Usage::

    check-scenario my_roundabout.net.xml            # or: python -m sumo_env.check ...
    check-scenario roundabout2
"""

from __future__ import annotations

import argparse
import sys

from sumo_env import backends
from sumo_env.backends.sumo.network import RoundaboutNetwork, check_routes_file
from sumo_env.cli import run_cli
from sumo_env.errors import ScenarioError
from sumo_env.scenarios import Scenario, load_scenario


def report(spec: str) -> str:
    scenario = load_scenario(spec)
    if scenario.network is None:
        raise ScenarioError(f"scenario {spec!r} has no SUMO network")
    net = RoundaboutNetwork(scenario.network, require_roundabout=scenario.roundabout)
    edge = net.net.getEdge
    lines = [f"scenario   {scenario.name}: {scenario.description or '(no description)'}", f"network    {scenario.network}"]
    for i, ring in enumerate(net.rings):
        ring_length = sum(edge(e).getLength() for e in ring.edges)
        speeds = sorted({round(edge(e).getSpeed(), 2) for e in ring.edges})
        lines.append(
            f"ring {i}     {len(ring.nodes)} nodes, {len(ring.edges)} edges, {ring.lanes} lane(s), radius {ring.radius:.1f} m, "
            f"length {ring_length:.1f} m, speed limit {', '.join(f'{s} m/s' for s in speeds)}, "
            f"centre ({ring.centre[0]:.1f}, {ring.centre[1]:.1f})"
        )
        for kind, edges in (("entry", ring.entries), ("exit ", ring.exits)):
            for e in edges:
                lanes, speed = edge(e).getLaneNumber(), edge(e).getSpeed()
                lines.append(f"  {kind}   {e}: {edge(e).getLength():.1f} m, {lanes} lane(s), {speed:.2f} m/s")
    if not net.rings:
        for kind, edges in (("entry", net.entries), ("exit ", net.exits)):
            for e in edges:
                lanes, speed = edge(e).getLaneNumber(), edge(e).getSpeed()
                lines.append(f"corridor {kind} {e}: {edge(e).getLength():.1f} m, {lanes} lane(s), {speed:.2f} m/s")
    pairs = net.od_pairs
    if not pairs:
        raise ScenarioError(f"network {scenario.network.name}: no entry has a route to any exit")
    dead = [e for e in net.entries if not any(p[0] == e for p in pairs)]
    if dead:
        raise ScenarioError(f"network {scenario.network.name}: entry {dead[0]!r} has no route to any exit")
    lines.append(f"routes     {len(pairs)} entry->exit pairs (U-turns excluded):")
    for entry, exit_ in pairs:
        route = net.route(entry, exit_)
        length = sum(net.edge_length(e) for e in route)
        lines.append(f"  {entry} -> {exit_}: {length:.1f} m via {' '.join(route)}")
    if scenario.routes is not None:
        types = check_routes_file(scenario.routes)
        lines.append(f"demand     {scenario.routes} (vTypes: {', '.join(types) or 'none'})")
    else:
        t = scenario.traffic
        lines.append(
            f"demand     generated: {t.vehicles_per_hour:g} veh/h per pair ({t.vehicles_per_hour * len(pairs):g} veh/h), "
            f"{t.idm_share:.0%} IDM / {1 - t.idm_share:.0%} Krauss (sigma {t.sigma}), speed factor {t.speed_factor}"
        )
    e = scenario.episode
    lines.append(f"episode    max {e.max_time:g} s after a {e.warmup:g} s warm-up")
    lines.append(f"run        {run_once(scenario, 'sumo')}")
    if scenario.highway is not None:
        lines.append(f"highway    {run_once(scenario, 'highway')}")
    return "\n".join(lines)


def run_once(scenario: Scenario, backend: str) -> str:
    """A seeded reset and one step, the validation ``train`` would meet first; raises what they raise."""
    import numpy as np

    from sumo_env.env import DrivingEnv

    env = DrivingEnv(**{"backend": backend, "scenario": scenario})
    try:
        env.reset(seed=0)
        env.step(np.zeros(2, dtype=np.float32))
    finally:
        env.close()
    return f"a seeded reset and a step on {backends.get(backend).title}: ok"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="check-scenario", description=__doc__.splitlines()[0])
    p.add_argument("scenario", help="scenario name, folder, scenario.toml or .net.xml")
    args = p.parse_args(argv)
    return run_cli("check-scenario", lambda: print(report(args.scenario)))


if __name__ == "__main__":
    sys.exit(main())
