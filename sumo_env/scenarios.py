"""Scenario metadata: which network, how much traffic, how long an episode, where the ego may go.

A scenario is one of

* a name of a folder under ``networks/`` (``"roundabout"``, ``"roundabout2"``, ``"tiny"``),
* a folder holding a ``scenario.toml`` or a single ``*.net.xml``,
* a ``scenario.toml`` file, or
* a ``.net.xml`` file (any network, e.g. drawn in netedit), with default metadata.

``scenario.toml`` (every key optional; unknown keys are an error)::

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
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sumo_env.config import from_mapping
from sumo_env.errors import ScenarioError

#: The folder of shipped scenarios (the repository's ``networks/``).
NETWORKS_DIR = Path(__file__).resolve().parents[1] / "networks"
METADATA_FILE = "scenario.toml"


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
        if self.vehicles_per_hour < 0:
            raise ScenarioError(f"traffic.vehicles_per_hour must be >= 0, got {self.vehicles_per_hour}")
        if not 0.0 <= self.idm_share <= 1.0:
            raise ScenarioError(f"traffic.idm_share must be in [0, 1], got {self.idm_share}")


@dataclass(frozen=True)
class EpisodeConfig:
    """Episode timing."""

    max_time: float = 60.0
    """Simulated seconds before the episode is truncated."""
    warmup: float = 60.0
    """Seconds of traffic simulated before the ego enters."""


@dataclass(frozen=True)
class EgoConfig:
    """Where the ego may drive."""

    entries: tuple[str, ...] = ()
    """Edge ids the ego may start on; empty = every entry of the roundabout(s)."""
    exits: tuple[str, ...] = ()
    """Edge ids the ego may leave by; empty = every exit."""
    depart_speed: float = 5.0
    """Speed at insertion (m/s)."""


@dataclass(frozen=True)
class Scenario:
    """A resolved scenario: files plus metadata."""

    name: str
    network: Path | None
    """The SUMO network (None for a highway-env-only scenario)."""
    routes: Path | None = None
    roundabout: bool = True
    """The network must have a roundabout (False: a corridor such as a highway or a merge)."""
    description: str = ""
    traffic: TrafficConfig = field(default_factory=TrafficConfig)
    episode: EpisodeConfig = field(default_factory=EpisodeConfig)
    ego: EgoConfig = field(default_factory=EgoConfig)


def known_scenarios() -> list[str]:
    """Names of the scenarios shipped under ``networks/``."""
    if not NETWORKS_DIR.is_dir():
        return []
    return sorted(p.name for p in NETWORKS_DIR.iterdir() if _is_scenario_folder(p))


def _is_scenario_folder(path: Path) -> bool:
    """A ``scenario.toml``, or a single ``.net.xml`` (a network saved from netedit, default metadata)."""
    return (path / METADATA_FILE).is_file() or len(list(path.glob("*.net.xml"))) == 1


def load_scenario(spec: str | Path) -> Scenario:
    """Resolve a scenario name or path (see module docstring) or raise :class:`ScenarioError`."""
    path = Path(spec)
    if not path.exists():
        shipped = NETWORKS_DIR / str(spec)
        if isinstance(spec, str) and "/" not in spec and shipped.is_dir() and _is_scenario_folder(shipped):
            path = shipped
        else:
            raise ScenarioError(
                f"unknown scenario {str(spec)!r}: neither a scenario under networks/ "
                f"(known: {', '.join(known_scenarios())}) nor an existing path"
            )
    if path.is_dir():
        if (path / METADATA_FILE).is_file():
            return _from_toml(path / METADATA_FILE)
        nets = sorted(path.glob("*.net.xml"))
        if len(nets) != 1:
            raise ScenarioError(f"scenario folder {path} has no {METADATA_FILE} and {len(nets)} .net.xml files (need 1)")
        return Scenario(name=path.name, network=nets[0])
    if path.suffix == ".toml":
        return _from_toml(path)
    if path.name.endswith(".net.xml"):
        return Scenario(name=path.name[: -len(".net.xml")], network=path)
    raise ScenarioError(f"scenario path {path} is neither a folder, a .toml nor a .net.xml file")


def _from_toml(path: Path) -> Scenario:
    try:
        data: dict[str, Any] = tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"{path}: not valid TOML: {exc}") from exc
    sections = {"traffic": TrafficConfig, "episode": EpisodeConfig, "ego": EgoConfig}
    known = {"description", "network", "routes", "roundabout", *sections}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ScenarioError(f"{path}: unknown key(s) {', '.join(unknown)}; known: {', '.join(sorted(known))}")
    parsed: dict[str, Any] = {}
    for key, cls in sections.items():
        values = dict(data.get(key, {}))
        for k, v in values.items():
            if isinstance(v, list):
                values[k] = tuple(v)
        try:
            parsed[key] = from_mapping(cls, values, where=key)
        except (TypeError, ValueError) as exc:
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
        description=str(data.get("description", "")),
        roundabout=bool(data.get("roundabout", True)),
        **parsed,
    )
