"""What a SUMO network offers the driving task, derived from its structure alone.

Roundabouts come from ``sumolib`` (an explicit ``<roundabout>`` element or netconvert's
guess); entries and exits are the edges that join a ring node from outside the ring,
never read from edge names, so a network drawn in netedit works as one built from
plain XML.
"""

from __future__ import annotations

import math
import re
import xml.sax
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from xml.etree import ElementTree

import sumolib

from sumo_env.errors import ScenarioError

PASSENGER = "passenger"
#: A network file larger than this is refused before parsing (sumolib's parse time grows faster than linearly; a
#: 200 MB file took over 300 s). The shipped roundabouts are under 0.1 MB; a city district is a few MB.
MAX_NETWORK_BYTES = 50 * 10**6
#: Characters an edge or junction id must not hold: whitespace separates ids in SUMO's lists (incLanes, routes).
BAD_ID = re.compile(r"[\s\"'<>&,;]")


@dataclass(frozen=True)
class Ring:
    """One roundabout: its nodes, ring edges and the edges that enter and leave it."""

    nodes: tuple[str, ...]
    edges: tuple[str, ...]
    entries: tuple[str, ...]
    exits: tuple[str, ...]
    centre: tuple[float, float]
    radius: float
    lanes: int


class RoundaboutNetwork:
    """A parsed SUMO network with at least one roundabout (or, with ``require_roundabout=False``,
    a corridor such as a highway or a merge, whose entries and exits are its fringe edges)."""

    def __init__(self, path: str | Path, require_roundabout: bool = True):
        self.path = Path(path)
        if not self.path.is_file():
            raise ScenarioError(f"network file {self.path} does not exist")
        size = self.path.stat().st_size
        if size > MAX_NETWORK_BYTES:
            raise ScenarioError(
                f"network file {self.path} is {size / 1e6:.0f} MB: more than the {MAX_NETWORK_BYTES // 10**6} MB a "
                "roundabout scenario may have (cut the network to the area around the junction, e.g. netconvert "
                "--keep-edges.in-boundary)"
            )
        try:
            self.net = sumolib.net.readNet(str(self.path), withInternal=False)
        except (xml.sax.SAXException, ValueError, KeyError, AttributeError, IndexError) as exc:
            raise ScenarioError(f"network file {self.path} does not parse: {_one_line(exc)}") from exc
        if not self.net.getEdges():
            raise ScenarioError(f"network file {self.path} has no edges (is it a SUMO .net.xml?)")
        self._check_elements()
        self.rings = tuple(self._ring(r) for r in self.net.getRoundabouts())
        if not self.rings and require_roundabout:
            raise ScenarioError(f"network {self.path} has no roundabout (no <roundabout> element, and netconvert found none)")
        drivable = [e for e in self.net.getEdges() if _drivable(e)]
        self._fringe_in = tuple(e.getID() for e in drivable if not any(_drivable(i) for i in e.getFromNode().getIncoming()))
        self._fringe_out = tuple(e.getID() for e in drivable if not any(_drivable(o) for o in e.getToNode().getOutgoing()))

    def _check_elements(self) -> None:
        """Ids SUMO's lists cannot hold, and lanes without a positive length or speed, named in one line."""
        for kind, items in (("edge", self.net.getEdges()), ("junction", self.net.getNodes())):
            for item in items:
                if BAD_ID.search(item.getID()):
                    raise ScenarioError(
                        f"network {self.path}: {kind} id {item.getID()!r} holds a space, a quote or one of <>&,; "
                        "(SUMO separates ids in lists by spaces): rename it"
                    )
        for _event, element in ElementTree.iterparse(self.path):  # internal (junction) lanes included
            if element.tag == "lane":
                length, speed = _number(element.get("length")), _number(element.get("speed"))
                if not length > 0 or not speed > 0:
                    raise ScenarioError(
                        f"network {self.path}: lane {element.get('id')!r} has length {element.get('length')} and "
                        f"speed {element.get('speed')}: both must be positive numbers"
                    )
            element.clear()

    def _ring(self, roundabout: sumolib.net.roundabout.Roundabout) -> Ring:
        ring_edges = set(roundabout.getEdges())
        node_ids = tuple(roundabout.getNodes())
        missing = [n for n in node_ids if not self.net.hasNode(n)] + [e for e in sorted(ring_edges) if not self.net.hasEdge(e)]
        if missing or not node_ids or not ring_edges:
            raise ScenarioError(
                f"network {self.path}: a <roundabout> names nodes or edges the network does not have "
                f"({', '.join(missing) or 'none listed'})"
            )
        entries: list[str] = []
        exits: list[str] = []
        for node_id in node_ids:
            node = self.net.getNode(node_id)
            entries += [e.getID() for e in node.getIncoming() if e.getID() not in ring_edges and _drivable(e)]
            exits += [e.getID() for e in node.getOutgoing() if e.getID() not in ring_edges and _drivable(e)]
        coords = [self.net.getNode(n).getCoord() for n in node_ids]
        cx = sum(c[0] for c in coords) / len(coords)
        cy = sum(c[1] for c in coords) / len(coords)
        radius = sum(math.hypot(c[0] - cx, c[1] - cy) for c in coords) / len(coords)
        lanes = max(self.net.getEdge(e).getLaneNumber() for e in ring_edges)
        return Ring(node_ids, tuple(sorted(ring_edges)), tuple(entries), tuple(exits), (cx, cy), radius, lanes)

    @property
    def entries(self) -> tuple[str, ...]:
        """Every edge that enters a roundabout (on a corridor: every edge where traffic comes in)."""
        return tuple(e for r in self.rings for e in r.entries) if self.rings else self._fringe_in

    @property
    def exits(self) -> tuple[str, ...]:
        """Every edge that leaves a roundabout (on a corridor: every edge where traffic leaves)."""
        return tuple(e for r in self.rings for e in r.exits) if self.rings else self._fringe_out

    @property
    def reference_point(self) -> tuple[float, float]:
        """The origin of the ego's observed position: the first roundabout's centre, else the network's."""
        if self.rings:
            return self.rings[0].centre
        (xmin, ymin), (xmax, ymax) = self.net.getBBoxXY()
        return ((xmin + xmax) / 2, (ymin + ymax) / 2)

    def route(self, entry: str, exit_: str) -> tuple[str, ...]:
        """Edges from ``entry`` to ``exit_`` (shortest path), or :class:`ScenarioError`."""
        for edge in (entry, exit_):
            if not self.net.hasEdge(edge):
                raise ScenarioError(f"network {self.path.name} has no edge {edge!r}")
        path, _cost = self.net.getShortestPath(self.net.getEdge(entry), self.net.getEdge(exit_), vClass=PASSENGER)
        if not path:
            raise ScenarioError(f"network {self.path.name}: no route from entry {entry!r} to exit {exit_!r}")
        return tuple(e.getID() for e in path)

    def is_u_turn(self, entry: str, exit_: str) -> bool:
        """True when ``exit_`` leads back to where ``entry`` came from (same arm)."""
        a, b = self.net.getEdge(entry), self.net.getEdge(exit_)
        return a.getFromNode().getID() == b.getToNode().getID()

    @cached_property
    def od_pairs(self) -> tuple[tuple[str, str], ...]:
        """Every (entry, exit) pair with a route, U-turns excluded: the human demand's pairs."""
        pairs = []
        for entry in self.entries:
            for exit_ in self.exits:
                if self.is_u_turn(entry, exit_):
                    continue
                path, _ = self.net.getShortestPath(self.net.getEdge(entry), self.net.getEdge(exit_), vClass=PASSENGER)
                if path:
                    pairs.append((entry, exit_))
        return tuple(pairs)

    def edge_length(self, edge: str) -> float:
        return float(self.net.getEdge(edge).getLength())

    @cached_property
    def yield_links(self) -> dict[str, tuple[tuple[str, str], ...]]:
        """Right of way, from the junctions' request matrices: for every connection that must give way to another
        (a roundabout entry joining the ring, a minor road), its internal (via) lane -> the (incoming lane, via lane)
        of each connection it must give way to. A vehicle on such a via lane is inside a conflict area it must yield
        in; the vehicles on the listed lanes, or coming towards them, have priority over it there."""
        links: dict[str, tuple[tuple[str, str], ...]] = {}
        for node in self.net.getNodes():
            connections = [c for c in node.getConnections() if c.getViaLaneID()]
            for c in connections:
                prohibitors = tuple(
                    (p.getFromLane().getID(), p.getViaLaneID()) for p in connections if p is not c and node.forbids(p, c)
                )
                if prohibitors:
                    links[c.getViaLaneID()] = prohibitors
        return links

    def incoming_lanes(self, lane: str) -> tuple[tuple[str, str], ...]:
        """(incoming lane, via lane) of every connection into ``lane`` (a normal lane), for looking upstream."""
        edge_id, _, index = lane.rpartition("_")
        if not self.net.hasEdge(edge_id):
            return ()
        target = self.net.getEdge(edge_id).getLane(int(index))
        return tuple(
            (c.getFromLane().getID(), c.getViaLaneID())
            for incoming in target.getIncoming()
            for c in incoming.getOutgoing()
            if c.getToLane() is target and c.getViaLaneID()
        )


def _number(text: str | None) -> float:
    try:
        return float(text) if text is not None else math.nan
    except ValueError:
        return math.nan


def _drivable(edge: sumolib.net.edge.Edge) -> bool:
    return bool(edge.allows(PASSENGER))


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


#: Lane-change models SUMO accepts when the sublane model is on (--lateral-resolution).
SUBLANE_LANE_CHANGE_MODELS = ("SL2015",)


def check_routes_file(path: str | Path) -> list[str]:
    """The vType ids of a route file, or :class:`ScenarioError` for one the sublane model refuses.

    SUMO refuses an explicit ``laneChangeModel`` other than SL2015 once ``--lateral-resolution``
    is set, which the ego's lateral control needs; a vType without one gets SL2015.
    """
    path = Path(path)
    try:
        root = ElementTree.parse(path).getroot()
    except (ElementTree.ParseError, OSError) as exc:
        raise ScenarioError(f"routes file {path} does not parse: {_one_line(exc)}") from exc
    types = []
    for vtype in root.iter("vType"):
        model = vtype.get("laneChangeModel")
        if model is not None and model not in SUBLANE_LANE_CHANGE_MODELS:
            raise ScenarioError(
                f"routes file {path}: vType {vtype.get('id')!r} uses laneChangeModel={model!r}, which SUMO's sublane "
                'model refuses; use laneChangeModel="SL2015" or leave it out'
            )
        types.append(str(vtype.get("id")))
    return types


#: Metres between neighbouring copies of a tiled network, beyond the network's own width (far beyond sensing).
TILE_MARGIN = 500.0
#: The id prefix of copy ``k`` of a tiled network.
TILE_PREFIX = "c{}_"


def copy_index(edge: str) -> int | None:
    """The copy ``k`` of a tiled network that ``edge`` (an id with :data:`TILE_PREFIX`) belongs to; None for an id
    without the prefix."""
    head, sep, _rest = edge.partition("_")
    if sep and len(head) > 1 and head[0] == "c" and head[1:].isdigit():
        return int(head[1:])
    return None


def tile_network(path: str | Path, copies: int, folder: str | Path) -> Path:
    """``copies`` disconnected copies of the network at ``path`` in one file, copy ``k``'s edge and junction ids
    prefixed ``c<k>_`` and shifted :data:`TILE_MARGIN` m past the one before it along x; netconvert rebuilds each
    copy's junctions as it built the original's. Made once per network and count (kept in ``folder``)."""
    import hashlib
    import os
    import tempfile

    import sumo as sumo_wheel

    path = Path(path)
    key = hashlib.sha1(path.read_bytes() + str(copies).encode()).hexdigest()[:16]
    out = Path(folder) / f"tiled-{key}.net.xml"
    if out.is_file():
        return out
    (xmin, _), (xmax, _) = sumolib.net.readNet(str(path)).getBBoxXY()
    spacing = (xmax - xmin) + TILE_MARGIN
    netconvert = str(Path(sumo_wheel.SUMO_HOME) / "bin" / "netconvert")
    env = {**os.environ, "SUMO_HOME": str(sumo_wheel.SUMO_HOME)}
    out.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=out.parent) as tmp:
        parts = []
        for k in range(copies):
            part = Path(tmp) / f"copy{k}.net.xml"
            _netconvert(
                [
                    netconvert,
                    "-s",
                    str(path),
                    "--prefix",
                    TILE_PREFIX.format(k),
                    "--offset.x",
                    f"{k * spacing:.2f}",
                    "-o",
                    str(part),
                ],
                env,
                path,
            )
            parts.append(str(part))
        merged = Path(tmp) / "tiled.net.xml"
        _netconvert([netconvert, "-s", ",".join(parts), "-o", str(merged)], env, path)
        os.replace(merged, out)
    return out


def _netconvert(args: list[str], env: dict[str, str], source: Path) -> None:
    import subprocess

    try:
        done = subprocess.run([*args, "--no-warnings", "true"], capture_output=True, text=True, env=env, timeout=300, check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise ScenarioError(f"network {source}: netconvert could not tile it ({_one_line(exc)})") from exc
    if done.returncode != 0:
        raise ScenarioError(f"network {source}: netconvert could not tile it: {_one_line(Exception(done.stderr[-300:]))}")
