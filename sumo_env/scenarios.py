"""Scenarios: which network, how much traffic, how long an episode, where the ego may go.

:func:`load_scenario` resolves a scenario once, at the edge (``gym.make``, a CLI); the
resulting :class:`Scenario` is what every layer uses: its ``name`` keys hyperparameter
sections, run and evaluation folders, and both backends build from it. A scenario is

* the name of a shipped scenario (``"roundabout"``, ``"roundabout2"``, ``"tiny"``, ...:
  :func:`known_scenarios`, folders of the package's ``networks/``, found with
  :func:`networks_dir`),
* a folder holding a ``scenario.toml`` or a single ``*.net.xml``,
* a ``scenario.toml`` file, or
* a ``.net.xml`` file (any network, e.g. drawn in netedit), with default metadata.

``scenario.toml`` (every key optional; unknown keys and values of the wrong type are an
error)::

    description = "one-lane roundabout"
    network = "roundabout.net.xml"      # relative to the toml file
    roundabout = true                   # false: a corridor (highway, merge); entries/exits = fringe edges
    routes = "my.rou.xml"               # optional: your own demand instead of the generated one

    [traffic]
    vehicles_per_hour = 100             # per entry->exit pair, exponential headways
    idm_share = 0.5                     # share of IDM drivers; the rest are Krauss
    sigma = 0.5                         # Krauss driver imperfection
    speed_factor = "normc(1,0.1,0.8,1.2)"
    depart_lane = "best"                # SUMO departLane of the human flows

    [episode]
    max_time = 60.0                     # simulated seconds before truncation
    warmup = 60.0                       # seconds of traffic before the ego enters

    [ego]
    entries = []                        # edge ids the ego may start on; empty = all
    exits = []                          # edge ids the ego may leave by; empty = all
    depart_speed = 5.0                  # m/s

    [highway]                           # the same task on highway-env (see HighwayConfig)
    road = "roundabout"
    entries = ["ser-ses", "eer-ees"]
    exits = ["sxr", "exr"]
    ego_start = 44.5

A scenario without a ``[highway]`` table runs on SUMO only.
"""

from __future__ import annotations

import importlib.resources
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sumo_env.config import MAX_EPISODE_TIME, check_types, from_mapping
from sumo_env.errors import ScenarioError, SumoEnvError

METADATA_FILE = "scenario.toml"
#: Upper bounds of the values a scenario may set (beyond them SUMO runs out of memory or never returns).
MAX_VEHICLES_PER_HOUR = 10_000.0
MAX_WARMUP = 3600.0
MAX_DEPART_SPEED = 70.0
RESTORE_MODES = ("load_state", "replay")
#: SUMO's departLane values (besides a lane index) that the human flows may use.
DEPART_LANES = ("random", "free", "allowed", "best", "first")


def check_distribution(text: str, where: str) -> tuple[float, float, float, float]:
    """SUMO's ``normc(mean,deviation,min,max)`` or a positive number, as (mean, deviation, min, max)."""
    body = text.replace(" ", "")
    try:
        if body.startswith("normc(") and body.endswith(")"):
            mean, dev, low, high = (float(v) for v in body[6:-1].split(","))
        else:
            mean = low = high = float(body)
            dev = 0.0
    except ValueError:
        raise ScenarioError(f"{where} {text!r} must be 'normc(mean,deviation,min,max)' or a number") from None
    if not (0 < low <= mean <= high and dev >= 0) or not all(map(math.isfinite, (mean, dev, low, high))):
        raise ScenarioError(f"{where} {text!r}: needs 0 < min <= mean <= max and a deviation >= 0")
    return mean, dev, low, high


#: The highway-env roads a ``[highway]`` table can build.
HIGHWAY_ROADS = ("roundabout", "highway", "merge")


def networks_dir() -> Path:
    """The folder of shipped scenarios (package data of ``sumo_env``, found with importlib.resources)."""
    return Path(str(importlib.resources.files("sumo_env").joinpath("networks")))


@dataclass(frozen=True)
class TrafficConfig:
    """Human-driven demand between every entry and every exit."""

    vehicles_per_hour: float = 100.0
    """Flow per entry->exit pair (veh/h), exponential headways."""
    idm_share: float = 0.5
    """Share of IDM drivers; the rest drive Krauss."""
    sigma: float = 0.5
    """Krauss driver imperfection."""
    speed_factor: str = "normc(1,0.1,0.8,1.2)"
    """SUMO distribution of drivers' speed factor (chosen speed / limit)."""
    depart_lane: str = "best"
    """SUMO departLane of the human flows ("best", "random", "free", ...)."""

    def __post_init__(self) -> None:
        check_types(self, "traffic")
        if not 0 <= self.vehicles_per_hour <= MAX_VEHICLES_PER_HOUR:
            raise ScenarioError(
                f"traffic.vehicles_per_hour must be in [0, {MAX_VEHICLES_PER_HOUR}] (per entry->exit pair), "
                f"got {self.vehicles_per_hour}"
            )
        if not self.sigma >= 0 or self.sigma > 1:
            raise ScenarioError(f"traffic.sigma must be in [0, 1], got {self.sigma}")
        if not (self.depart_lane in DEPART_LANES or (self.depart_lane.isdigit() and int(self.depart_lane) < 16)):
            raise ScenarioError(
                f"traffic.depart_lane must be a lane index or one of {', '.join(DEPART_LANES)}, got {self.depart_lane!r}"
            )
        check_distribution(self.speed_factor, "traffic.speed_factor")
        if not 0.0 <= self.idm_share <= 1.0:
            raise ScenarioError(f"traffic.idm_share must be in [0, 1], got {self.idm_share}")


@dataclass(frozen=True)
class EpisodeConfig:
    """Episode timing."""

    max_time: float = 60.0
    """Simulated seconds before the episode is truncated."""
    warmup: float = 60.0
    """Seconds of traffic simulated before the ego enters."""
    restore: str = "load_state"
    """How SUMO returns to a saved traffic state at a reset: "load_state" (SUMO's loadState, a few ms) or
    "replay" (restart with the seed and simulate up to it again). SUMO 1.28's loadState is not reproducible on
    multi-lane corridors (the same seed gave episodes centimetres apart, measured), so those scenarios replay."""

    def __post_init__(self) -> None:
        check_types(self, "episode")
        if self.restore not in RESTORE_MODES:
            raise ScenarioError(f"episode.restore must be one of {', '.join(RESTORE_MODES)}, got {self.restore!r}")
        if not 0 < self.max_time <= MAX_EPISODE_TIME:
            raise ScenarioError(f"episode.max_time must be in (0, {MAX_EPISODE_TIME:g}] s, got {self.max_time}")
        if not 0 <= self.warmup <= MAX_WARMUP:
            raise ScenarioError(f"episode.warmup must be in [0, {MAX_WARMUP:g}] s, got {self.warmup}")


@dataclass(frozen=True)
class EgoConfig:
    """Where the ego may drive."""

    entries: tuple[str, ...] = ()
    """Edge ids the ego may start on; empty = every entry of the roundabout(s)."""
    exits: tuple[str, ...] = ()
    """Edge ids the ego may leave by; empty = every exit."""
    depart_speed: float = 5.0
    """Speed at insertion (m/s)."""

    def __post_init__(self) -> None:
        check_types(self, "ego")
        if not 0 <= self.depart_speed <= MAX_DEPART_SPEED:
            raise ScenarioError(f"ego.depart_speed must be in [0, {MAX_DEPART_SPEED:g}] m/s, got {self.depart_speed}")


@dataclass(frozen=True)
class HighwayConfig:
    """The scenario on highway-env: which of its roads, where the ego and the human demand go.

    Edges are ``"start-end"`` node pairs of highway-env's road graph (``"ser-ses"``), exits
    its destination nodes (``"sxr"``). Traffic volume and episode length are the scenario's
    own (``[traffic]``, ``[episode]``), so both simulators run the same demand.
    """

    road: str = "roundabout"
    """highway-env road to build: "roundabout" (RoundaboutEnv's), "highway" (HighwayEnv's straight road) or
    "merge" (MergeEnv's main road with an on-ramp)."""
    entries: tuple[str, ...] = ()
    """First edges of the ego's possible routes and of the human demand."""
    exits: tuple[str, ...] = ()
    """Destination nodes of the ego and of the human demand."""
    ego_start: float = 0.0
    """Longitudinal position of the ego on its first edge (m)."""
    ego_entries: tuple[str, ...] = ()
    """Entries the ego may use (empty: all)."""
    human_entries: tuple[str, ...] = ()
    """Entries of human demand (empty: all)."""
    u_turns: tuple[str, ...] = ()
    """"entry start node-exit node" pairs that leave by the arm they came in on (never driven)."""
    goal_distance: float | None = None
    """Route length to drive (m); None: to the end of the last edge."""
    ring_lanes: int = 2
    """Roundabout: lanes of the ring (1 keeps the outer one, which the arms meet)."""
    lanes: int = 4
    """Highway: number of lanes."""
    ring_speed_limit: float | None = None
    """Roundabout: speed limit set on the ring lanes (m/s); None keeps highway-env's."""
    arm_speed_limit: float | None = None
    """Roundabout: speed limit set on the arms (m/s); None keeps highway-env's."""
    road_speed_limit: float | None = None
    """Highway and merge: speed limit set on every lane (m/s); None keeps highway-env's."""
    initial_density: int = 0
    """Vehicles placed at random on a straight road before the warm-up."""
    warmup: float | None = None
    """Warm-up (s) in place of the scenario's: a road filled by ``initial_density`` needs little."""

    def __post_init__(self) -> None:
        check_types(self, "highway")
        if self.road not in HIGHWAY_ROADS:
            raise ScenarioError(f"highway.road must be one of {', '.join(HIGHWAY_ROADS)}, got {self.road!r}")
        if not self.entries or not self.exits:
            raise ScenarioError("highway.entries and highway.exits must each name at least one edge / node")
        for name in ("entries", "ego_entries", "human_entries", "u_turns"):
            for edge in getattr(self, name):
                if len(edge.split("-")) != 2:
                    raise ScenarioError(f"highway.{name}: {edge!r} is not a 'start-end' node pair")
        for name in ("ego_entries", "human_entries"):
            unknown = sorted(set(getattr(self, name)) - set(self.entries))
            if unknown:
                raise ScenarioError(f"highway.{name}: {', '.join(unknown)} not among highway.entries")
        if not 1 <= self.ring_lanes <= 2 or not 1 <= self.lanes <= 8:
            raise ScenarioError(
                f"highway.ring_lanes must be 1 or 2 and highway.lanes in [1, 8], got {self.ring_lanes}, {self.lanes}"
            )
        if self.ego_start < 0 or (self.goal_distance is not None and self.goal_distance <= 0):
            raise ScenarioError("highway.ego_start must be >= 0 and highway.goal_distance > 0")
        if self.initial_density < 0 or (self.warmup is not None and self.warmup < 0):
            raise ScenarioError("highway.initial_density and highway.warmup must be >= 0")
        for name in ("ring_speed_limit", "arm_speed_limit", "road_speed_limit"):
            value = getattr(self, name)
            if value is not None and not value > 0:
                raise ScenarioError(f"highway.{name} must be > 0, got {value}")


@dataclass(frozen=True)
class Scenario:
    """A resolved scenario: files plus metadata."""

    name: str
    """Short name: keys hyperparameter sections and names run and evaluation folders."""
    network: Path | None
    """The SUMO network (None for a scenario that only runs on highway-env)."""
    routes: Path | None = None
    """A route file of the user's own demand, in place of the generated one."""
    roundabout: bool = True
    """The network must have a roundabout (False: a corridor such as a highway or a merge)."""
    description: str = ""
    traffic: TrafficConfig = field(default_factory=TrafficConfig)
    episode: EpisodeConfig = field(default_factory=EpisodeConfig)
    ego: EgoConfig = field(default_factory=EgoConfig)
    highway: HighwayConfig | None = None
    """The same task on highway-env; None: SUMO only."""
    source: str = ""
    """What the scenario was loaded from: a shipped name, or the absolute path of a file or folder."""

    @property
    def spec(self) -> str:
        """A string :func:`load_scenario` resolves to this scenario again (for run configs)."""
        return self.source or self.name


def known_scenarios() -> list[str]:
    """Names of the shipped scenarios."""
    root = networks_dir()
    if not root.is_dir():
        return []
    return sorted(p.name for p in root.iterdir() if _is_scenario_folder(p))


def _is_scenario_folder(path: Path) -> bool:
    """A ``scenario.toml``, or a single ``.net.xml`` (a network saved from netedit, default metadata)."""
    return (path / METADATA_FILE).is_file() or len(list(path.glob("*.net.xml"))) == 1


def load_scenario(spec: str | Path | Scenario) -> Scenario:
    """Resolve a scenario name or path (see module docstring) or raise :class:`ScenarioError`.

    A :class:`Scenario` is returned as it is, so layers that receive one never resolve it again.
    """
    if isinstance(spec, Scenario):
        return spec
    if not isinstance(spec, str | Path):
        raise ScenarioError(f"scenario must be a name or a path, got {type(spec).__name__} {spec!r}")
    text = str(spec)
    if "," in text:
        raise ScenarioError(f"scenario path {text!r} contains a comma, which SUMO reads as a list separator: rename it")
    path = Path(spec)
    shipped = isinstance(spec, str) and "/" not in text and not path.exists()
    if shipped:
        folder = networks_dir() / text
        if not (text and folder.is_dir() and _is_scenario_folder(folder)):
            raise ScenarioError(
                f"unknown scenario {text!r}: neither a shipped scenario (known: {', '.join(known_scenarios())}) "
                "nor an existing path"
            )
        path = folder
    elif not path.exists():
        raise ScenarioError(f"unknown scenario {text!r}: no such file or folder")
    source = text if shipped else str(path.resolve())
    if path.is_dir():
        if (path / METADATA_FILE).is_file():
            return _from_toml(path / METADATA_FILE, source)
        nets = sorted(path.glob("*.net.xml"))
        if len(nets) != 1:
            raise ScenarioError(f"scenario folder {path} has no {METADATA_FILE} and {len(nets)} .net.xml files (need 1)")
        return Scenario(name=path.name, network=nets[0], source=source)
    if path.suffix == ".toml":
        return _from_toml(path, source)
    if path.name.endswith(".net.xml"):
        return Scenario(name=path.name[: -len(".net.xml")], network=path, source=source)
    raise ScenarioError(f"scenario path {path} is neither a folder, a .toml nor a .net.xml file")


_SECTIONS: dict[str, type] = {"traffic": TrafficConfig, "episode": EpisodeConfig, "ego": EgoConfig, "highway": HighwayConfig}
_TOP_LEVEL = ("description", "network", "routes", "roundabout")


def _from_toml(path: Path, source: str) -> Scenario:
    try:
        data: dict[str, Any] = tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"{path}: not valid TOML: {exc}") from exc
    except OSError as exc:
        raise ScenarioError(f"{path}: cannot be read ({exc.strerror})") from exc
    known = {*_TOP_LEVEL, *_SECTIONS}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ScenarioError(f"{path}: unknown key(s) {', '.join(unknown)}; known: {', '.join(sorted(known))}")
    parsed: dict[str, Any] = {}
    try:
        for key, cls in _SECTIONS.items():
            if key in data:
                parsed[key] = from_mapping(cls, data[key], where=key)
        for key in ("description", "network", "routes"):
            if key in data and not isinstance(data[key], str):
                raise ScenarioError(f"{key} must be a string, got {data[key]!r}")
        if "roundabout" in data and not isinstance(data["roundabout"], bool):
            raise ScenarioError(f"roundabout must be true or false, got {data['roundabout']!r}")
    except SumoEnvError as exc:
        raise ScenarioError(f"{path}: {exc}") from exc
    folder = path.parent
    network = folder / data.get("network", f"{folder.name}.net.xml")
    routes = folder / data["routes"] if "routes" in data else None
    if routes is not None and not routes.is_file():
        raise ScenarioError(f"{path}: routes file {routes} does not exist")
    return Scenario(
        name=folder.name if path.name == METADATA_FILE else path.stem,
        network=network,
        routes=routes,
        description=data.get("description", ""),
        roundabout=data.get("roundabout", True),
        source=source,
        **parsed,
    )
