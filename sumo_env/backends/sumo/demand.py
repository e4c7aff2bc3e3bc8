"""Human-driven demand for a SUMO scenario, written as a SUMO route file.

A vTypeDistribution of human drivers (Krauss with imperfection sigma and IDM, both with
a normal speed-factor spread and the SL2015 lane-change model that the sublane model
needs) and one flow per entry->exit pair with exponential headways. The ego's vType is
written here too.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from xml.sax.saxutils import quoteattr

from sumo_env.action import MAX_LATERAL_SPEED
from sumo_env.errors import UsageError
from sumo_env.scenarios import TrafficConfig

EGO_TYPE = "ego"
HUMAN_TYPE = "human"


EGO_VTYPE = (
    f'<vType id="{EGO_TYPE}" carFollowModel="Krauss" sigma="0" laneChangeModel="SL2015" vClass="passenger" '
    f'maxSpeedLat="{MAX_LATERAL_SPEED}" lcAccelLat="10" latAlignment="center" accel="10" decel="10" '
    'emergencyDecel="10" color="1,0,0"/>'
)
"""The ego's vType: no driver imperfection, accelerations wide enough that the env's own
clamp (:mod:`sumo_env.action`) is the binding one, lateral speed as the action maps it."""


def routes_xml(pairs: Iterable[tuple[str, str]], traffic: TrafficConfig, scales: Sequence[float] | None = None) -> str:
    """The route file text: the ego's vType, human types, one flow per pair; ``scales`` (one per pair) multiply each
    pair's rate (a pair at 0 gets no flow)."""
    krauss = 1.0 - traffic.idm_share
    common = f'speedFactor={quoteattr(traffic.speed_factor)} laneChangeModel="SL2015" vClass="passenger"'
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<routes>", f"    {EGO_VTYPE}"]
    lines.append(f'    <vTypeDistribution id="{HUMAN_TYPE}">')
    if krauss > 0:
        lines.append(
            f'        <vType id="human_krauss" carFollowModel="Krauss" sigma="{traffic.sigma}" {common} probability="{krauss}"/>'
        )
    if traffic.idm_share > 0:
        lines.append(f'        <vType id="human_idm" carFollowModel="IDM" {common} probability="{traffic.idm_share}"/>')
    lines.append("    </vTypeDistribution>")
    base = traffic.vehicles_per_hour / 3600.0
    pairs = list(pairs)
    if scales is not None and len(scales) != len(pairs):
        raise UsageError(f"routes_xml: {len(scales)} scales for {len(pairs)} pairs")
    for i, (entry, exit_) in enumerate(pairs):
        rate = base * (scales[i] if scales is not None else 1.0)
        if rate > 0:
            lines.append(
                f'    <flow id="h{i}_{entry}_{exit_}" type="{HUMAN_TYPE}" from={quoteattr(entry)} to={quoteattr(exit_)} '
                f'begin="0" end="1e9" period="exp({rate:.6g})" departLane={quoteattr(traffic.depart_lane)} departSpeed="max"/>'
            )
    lines.append("</routes>")
    return "\n".join(lines) + "\n"


def ego_type_xml() -> str:
    """A route file with only the ego's vType, for scenarios that bring their own demand."""
    return f'<?xml version="1.0" encoding="UTF-8"?>\n<routes>\n    {EGO_VTYPE}\n</routes>\n'


def write_routes(
    path: Path, pairs: Iterable[tuple[str, str]], traffic: TrafficConfig, scales: Sequence[float] | None = None
) -> Path:
    """Write :func:`routes_xml` to ``path`` and return it."""
    path.write_text(routes_xml(pairs, traffic, scales))
    return path
