"""Test metrics of the paper's section IV-B, from the env's per-step ``info``.

Per test episode the recorder keeps the step means of the reward terms that the paper
scores (lane-centering R_LC, efficiency, comfort, energy), the collision and arrival
flags, the return and the length. :func:`aggregate` averages the per-episode means over
episodes (each episode weighs the same) and computes the collision-rate score of eq. 13:

    collision score = 1 - 1000 * collisions / total_steps, clipped to [0, 1]

which is one minus the collisions per thousand control steps; collisions per episode and
the success rate (arrived without collision) are reported beside it.

The headline is the **driving score** (:mod:`agents.scores`: route completion times
multipliers for at-fault collisions, leaving the road and each infraction, times a weighted
average of the paper's indicators) with the **success rate** and the **safety events per
1,000 crossings** (at-fault collisions plus right-of-way violations, each episode one
crossing: what the safety-first ranking of ``compare`` sorts by); beside them collisions split by fault and
per hour and per 1,000 km of driving (eq. 13 counts per 0.5 s control step, so another
control period gives the same driving another score), and the efficiency read three ways:
against each lane's own limit (the paper's eq. 4, junction lanes included), against the
arm's limit (the highest on the route), and as the mean travel speed and time per route.

Beside them, :func:`aggregate` reports objective **behaviour scores**
(``result["behaviour"]``), the repeatable stand-in for the paper's expert ratings of its
transfer study (Table IV), computed on any scenario and backend from the same ``info``:

* lane-keeping: mean absolute lane offset (m), mean absolute heading error to the lane
  (degrees), share of time out of lane (the car's body, 1.8 m wide, crosses a marking:
  ``|offset| > (lane width - 1.8) / 2``);
* car-following, over the steps with a leader in the ego's lane less than
  :data:`FOLLOW_GAP` m ahead while moving (> 1 m/s): time headway (gap / speed) median,
  10th percentile and share under 1 s; speed-tracking error of the leader (RMS of ego
  speed minus leader speed, m/s, while following closely: headway under 3 s); TTC 5th
  percentile and median over the steps with a finite TTC, and the share of all steps with
  TTC under 3 s (the paper's threshold);
* lane changes: completed changes per episode (the lane offset jumps by more than 0.6
  lane widths between two steps, i.e. the ego's reference point crossed into the next
  lane); a merge counts as one. Success (arrived without collision) is the merge's
  completion score on the merge scenarios.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from agents import scores
from agents.ahp import INDICATORS, total_score
from sumo_env.frame import YIELD_GAP

#: info["rewards"] term -> indicator
STEP_TERMS = scores.STEP_TERMS


@dataclass
class EpisodeRecord:
    seed: int
    steps: int = 0
    episode_return: float = 0.0
    collided: bool = False
    arrived: bool = False
    success: bool = False
    truncated: bool = False
    time: float = 0.0
    entry: str = ""
    exit: str = ""
    means: dict[str, float] = field(default_factory=dict)
    mean_speed: float = 0.0
    min_ttc: float = math.inf
    at_fault_collision: bool = False
    """The ego caused its collision (:func:`sumo_env.frame.collision_at_fault`)."""
    off_road: bool = False
    distance: float = 0.0
    """Metres driven along the route."""
    route_length: float = 0.0
    route_completion: float = 0.0
    """Share of the route driven (1 on arrival)."""
    ttc_within_bound: float = 1.0
    """Share of steps with TTC >= :data:`agents.scores.TTC_BOUND`."""
    arm_limit: float = 0.0
    """The highest speed limit met on the route (the arms'), m/s."""
    driving_score: float = 0.0
    """The headline score of the episode (:mod:`agents.scores`)."""
    safety_interventions: int = 0
    """Actions the safety layer replaced (:mod:`agents.safety`; 0 without it)."""
    right_of_way_violations: int = 0
    """Conflict areas the ego entered ahead of a priority vehicle (:func:`sumo_env.frame.right_of_way_violation`)."""
    behaviour: dict[str, float] = field(default_factory=dict)
    """Per-episode lane-keeping means and lane-change count (see the module docstring)."""

    @property
    def not_at_fault_collision(self) -> bool:
        return self.collided and not self.at_fault_collision

    @property
    def crossed(self) -> bool:
        """The episode is a crossing (:func:`crossing`)."""
        return crossing(vars(self))[1] > 0

    @property
    def safety_events(self) -> int:
        """At-fault collisions and right-of-way violations (:func:`crossing`)."""
        return int(crossing(vars(self))[0])

    def subscores(self) -> dict[str, float]:
        """The driving score's weighted sub-scores."""
        return {**self.means, "ttc_within_bound": self.ttc_within_bound}


TRACE_KEYS = ("time", "x", "y", "speed", "speed_limit", "acceleration", "lane_offset", "ttc")
#: A leader closer than this (m, bumper to bumper) counts as followed.
FOLLOW_GAP = 50.0
CAR_WIDTH = 1.8
#: A step with a TTC under this (s) counts as a low-TTC step of the episode (a near-miss indicator, not a score).
LOW_TTC = 3.0
#: Speed tracking is scored while following closely: time headway under this (s).
CLOSE_HEADWAY = 3.0
#: A give-way entry taken with a priority vehicle under this (s) from the conflict point counts as a tight gap
#: (``entry_gaps_under_3s_share``; the violation's rule is ``sumo_env.frame.YIELD_GAP``, 2 s).
TIGHT_ENTRY_GAP = 3.0
LANE_CHANGE_JUMP = 0.6  # lane widths


class BehaviourSamples:
    """Per-step samples behind the behaviour scores of one episode."""

    def __init__(self) -> None:
        self.steps = 0
        self.abs_offset = 0.0  # sums over the episode's steps
        self.abs_heading = 0.0
        self.out_of_lane = 0
        self.headway: list[float] = []
        self.speed_error: list[float] = []
        self.ttc: list[float] = []
        self.low_ttc = 0
        self.lane_changes = 0
        self.entry_gaps: list[float] = []
        self._last_offset: float | None = None

    def add(self, info: dict[str, Any]) -> None:
        offset, width = float(info["lane_offset"]), float(info["lane_width"])
        self.steps += 1
        self.abs_offset += abs(offset)
        self.abs_heading += abs(math.degrees(float(info["heading_error"])))
        self.out_of_lane += abs(offset) > (width - CAR_WIDTH) / 2
        if self._last_offset is not None and abs(offset - self._last_offset) > LANE_CHANGE_JUMP * width:
            self.lane_changes += 1
        self._last_offset = offset
        ttc = float(info["ttc"])
        if math.isfinite(ttc):
            self.ttc.append(ttc)
        self.low_ttc += ttc < LOW_TTC
        entry_gap = float(info.get("right_of_way_gap", math.inf))
        if math.isfinite(entry_gap):  # entered a give-way conflict area with a priority vehicle coming
            self.entry_gaps.append(entry_gap)
        gap, speed = info.get("leader_gap"), float(info["speed"])
        if gap is not None and gap < FOLLOW_GAP and speed > 1.0:
            self.headway.append(float(gap) / speed)
            if gap / speed < CLOSE_HEADWAY:
                self.speed_error.append(speed - float(info["leader_speed"]))

    def episode_scores(self) -> dict[str, float]:
        n = max(1, self.steps)
        return {
            "abs_lane_offset": self.abs_offset / n,
            "abs_heading_error_deg": self.abs_heading / n,
            "out_of_lane_share": self.out_of_lane / n,
            "lane_changes": float(self.lane_changes),
        }


def behaviour_scores(episodes: list[EpisodeRecord], samples: list[BehaviourSamples]) -> dict[str, Any]:
    """The behaviour scores of the module docstring over test episodes (per-step pools for the distributions)."""
    steps = sum(e.steps for e in episodes)
    headway = np.concatenate([s.headway for s in samples]) if samples else np.zeros(0)
    speed_error = np.concatenate([s.speed_error for s in samples]) if samples else np.zeros(0)
    ttc = np.concatenate([s.ttc for s in samples]) if samples else np.zeros(0)
    entry_gaps = np.concatenate([s.entry_gaps for s in samples]) if samples else np.zeros(0)

    def pct(values: np.ndarray, q: float) -> float | None:
        return float(np.percentile(values, q)) if len(values) else None

    return {
        "abs_lane_offset": float(np.mean([e.behaviour["abs_lane_offset"] for e in episodes])),
        "abs_heading_error_deg": float(np.mean([e.behaviour["abs_heading_error_deg"] for e in episodes])),
        "out_of_lane_share": sum(s.out_of_lane for s in samples) / max(1, steps),
        "following_share": len(headway) / max(1, steps),
        "headway_median": pct(headway, 50),
        "headway_p10": pct(headway, 10),
        "headway_below_1s_share": float(np.mean(headway < 1.0)) if len(headway) else None,
        "speed_tracking_rmse": float(np.sqrt(np.mean(speed_error**2))) if len(speed_error) else None,
        "ttc_p5": pct(ttc, 5),
        "ttc_median": pct(ttc, 50),
        "ttc_below_3s_share": sum(s.low_ttc for s in samples) / max(1, steps),
        "lane_changes_per_episode": float(np.mean([e.behaviour["lane_changes"] for e in episodes])),
        "entry_gap_p5": pct(entry_gaps, 5),
        "entry_gap_median": pct(entry_gaps, 50),
        "entry_gaps_under_3s_share": float(np.mean(entry_gaps < TIGHT_ENTRY_GAP)) if len(entry_gaps) else None,
        "samples": {
            "headway": headway.round(3).tolist(),
            "ttc": ttc.round(3).tolist(),
            "entry_gap": entry_gaps.round(3).tolist(),
        },
    }


class EpisodeRecorder:
    """Accumulates one episode's steps (and, with ``trace=True``, keeps every step for plots)."""

    def __init__(self, seed: int, reset_info: dict[str, Any], trace: bool = False):
        self.record = EpisodeRecord(seed=seed, entry=str(reset_info.get("entry", "")), exit=str(reset_info.get("exit", "")))
        self._sums = dict.fromkeys(STEP_TERMS.values(), 0.0)
        self._speed = 0.0
        self._ttc_within_bound = 0
        self.samples = BehaviourSamples()
        self.trace: dict[str, Any] | None = None
        if trace:
            self.trace = {k: [float(reset_info.get(k, 0.0))] for k in TRACE_KEYS}
            self.trace["rewards"] = {}

    def add(self, reward: float, info: dict[str, Any], terminated: bool, truncated: bool) -> None:
        r = self.record
        r.steps += 1
        r.episode_return += float(reward)
        for term, indicator in STEP_TERMS.items():
            self._sums[indicator] += float(info["rewards"][term])
        self._speed += float(info["speed"])
        self.samples.add(info)
        r.min_ttc = min(r.min_ttc, float(info["ttc"]))
        self._ttc_within_bound += float(info["ttc"]) >= scores.TTC_BOUND
        if info["collided"] and not r.collided:
            r.at_fault_collision = bool(info.get("collision_at_fault", True))
        r.collided |= bool(info["collided"])
        r.arrived |= bool(info["arrived"])
        r.off_road |= bool(info.get("off_road", False))
        r.right_of_way_violations += bool(info.get("right_of_way_violation", False))
        r.time = float(info["time"])
        r.distance = float(info.get("progress", 0.0))
        r.route_length = float(info.get("route_length", 0.0))
        r.arm_limit = max(r.arm_limit, float(info.get("speed_limit", 0.0)))
        r.safety_interventions = int(info.get("safety_interventions", 0))
        if self.trace is not None:
            for k in TRACE_KEYS:
                self.trace[k].append(float(info[k]))
            for term, value in info["rewards"].items():
                self.trace["rewards"].setdefault(term, [float("nan")]).append(float(value))
        if terminated or truncated:
            r.truncated = bool(truncated)
            r.success = r.arrived and not r.collided

    def finish(self) -> EpisodeRecord:
        r = self.record
        n = max(1, r.steps)
        r.means = {k: v / n for k, v in self._sums.items()}
        r.mean_speed = self._speed / n
        r.ttc_within_bound = self._ttc_within_bound / n
        if r.arrived and not r.collided:
            r.route_completion = 1.0
        elif r.route_length > 0:
            r.route_completion = scores.route_completion(r.distance, r.route_length)
        r.driving_score = scores.driving_score(
            r.route_completion,
            r.at_fault_collision,
            r.off_road,
            r.subscores(),
            int(r.not_at_fault_collision),
            r.right_of_way_violations,
        )
        r.behaviour = self.samples.episode_scores()
        return r


def crossing(record: dict[str, Any]) -> tuple[float, float]:
    """(safety events, crossed) of one episode record (an :class:`EpisodeRecord` or its ``eval.json`` dict): the
    safety events are its at-fault collision and its right-of-way violations, what the safety-first ranking counts;
    it is a crossing (1.0) when it reached the exit or ended in a collision, or had a safety event: a time-out short
    of the exit (a car that never moves) crossed nothing (0.0)."""
    events = float(bool(record["at_fault_collision"])) + float(record.get("right_of_way_violations", 0))
    crossed = bool(record.get("arrived", record.get("success", False))) or bool(record.get("collided", False))
    return events, float(crossed or events > 0)


def collision_score(collisions: int, total_steps: int) -> float:
    """Eq. 13, clipped to [0, 1]."""
    if total_steps <= 0:
        return 0.0
    return float(min(1.0, max(0.0, 1.0 - 1000.0 * collisions / total_steps)))


def aggregate(
    episodes: list[EpisodeRecord], weights: dict[str, float], samples: list[BehaviourSamples] | None = None
) -> dict[str, Any]:
    """Table III indicators, total score and plain-reading companions over test episodes
    (and the behaviour scores, given the episodes' :class:`BehaviourSamples`)."""
    if not episodes:
        raise ValueError("no episodes to aggregate")
    steps = sum(e.steps for e in episodes)
    collisions = sum(e.collided for e in episodes)
    indicators = {"collision": collision_score(collisions, steps)}
    for indicator in STEP_TERMS.values():
        indicators[indicator] = float(np.mean([e.means[indicator] for e in episodes]))
    result = {
        "indicators": {k: indicators[k] for k in INDICATORS},
        "total": total_score(indicators, weights),
        "episodes": len(episodes),
        "total_steps": steps,
        "collisions": collisions,
        "collisions_per_episode": collisions / len(episodes),
        "success_rate": float(np.mean([e.success for e in episodes])),
        "arrival_rate": float(np.mean([e.arrived for e in episodes])),
        "mean_return": float(np.mean([e.episode_return for e in episodes])),
        "mean_episode_steps": steps / len(episodes),
        "mean_episode_time": float(np.mean([e.time for e in episodes])),
        "mean_speed": float(np.mean([e.mean_speed for e in episodes])),
        **headline(episodes),
    }
    if samples is not None:
        result["behaviour"] = behaviour_scores(episodes, samples)
    return result


def headline(episodes: list[EpisodeRecord]) -> dict[str, Any]:
    """The driving score and its companions over test episodes (module docstring)."""
    hours = sum(e.time for e in episodes) / 3600.0
    kilometres = sum(e.distance for e in episodes) / 1000.0
    collisions = sum(e.collided for e in episodes)
    at_fault = sum(e.at_fault_collision for e in episodes)
    arrived = [e for e in episodes if e.arrived and not e.collided]
    per_route: dict[str, list[EpisodeRecord]] = {}
    for e in arrived:
        per_route.setdefault(f"{e.entry}->{e.exit}", []).append(e)
    return {
        "driving_score": float(np.mean([e.driving_score for e in episodes])),
        "safety_interventions_per_episode": float(np.mean([e.safety_interventions for e in episodes])),
        "route_completion": float(np.mean([e.route_completion for e in episodes])),
        "collisions_at_fault": at_fault,
        "collisions_not_at_fault": collisions - at_fault,
        "right_of_way_violations": sum(e.right_of_way_violations for e in episodes),
        "crossings": sum(e.crossed for e in episodes),
        "safety_events_per_1000": _per_1000(sum(e.safety_events for e in episodes), sum(e.crossed for e in episodes)),
        "off_road_episodes": sum(e.off_road for e in episodes),
        "collisions_per_hour": collisions / hours if hours > 0 else 0.0,
        "collisions_per_1000_km": collisions / kilometres * 1000.0 if kilometres > 0 else 0.0,
        "subscores": {k: float(np.mean([e.subscores()[k] for e in episodes])) for k in scores.WEIGHTS},
        "efficiency_arm_limit": float(np.mean([e.mean_speed / e.arm_limit for e in episodes if e.arm_limit > 0] or [0.0])),
        "mean_travel_speed": float(np.mean([e.route_length / e.time for e in arrived if e.time > 0] or [0.0])),
        "mean_travel_time": float(np.mean([e.time for e in arrived] or [0.0])),
        "travel_times": {route: float(np.mean([e.time for e in group])) for route, group in sorted(per_route.items())},
    }


def _per_1000(events: int, crossings: int) -> float | None:
    """Events per 1,000 crossings; None without a crossing (a car that never moves)."""
    return 1000.0 * events / crossings if crossings else None


def records_as_dicts(episodes: list[EpisodeRecord]) -> list[dict[str, Any]]:
    out = []
    for e in episodes:
        d = asdict(e)
        d["min_ttc"] = None if math.isinf(e.min_ttc) else e.min_ttc
        out.append(d)
    return out


LABELS = {
    "collision": "collision score (eq. 13)",
    "lane_centering": "lane-centering",
    "efficiency": "efficiency",
    "comfort": "comfort",
    "energy": "energy",
}


def markdown_table(result: dict[str, Any], title: str = "") -> str:
    """The evaluate command's table: the headline first, then the paper's Table III, then the rest."""
    lines = [f"### {title}", ""] if title else []
    n = result["episodes"]
    lines += ["| headline | value |", "|---|---|"]
    lines.append(f"| **success rate** (arrived, no collision) | **{result['success_rate']:.1%}** |")
    lines.append(
        f"| **driving score** (route completion x no at-fault collision x on road x infractions x quality) | "
        f"**{result['driving_score']:.4f}** |"
    )
    lines.append(f"| route completion | {result['route_completion']:.1%} |")
    rate = result["safety_events_per_1000"]
    lines.append(
        f"| **safety events per 1,000 crossings** (at-fault collisions + right-of-way violations) | "
        f"**{'no crossing' if rate is None else f'{rate:.1f}'}** ({result['crossings']} crossings) |"
    )
    lines.append(
        f"| collisions: at fault / not at fault | {result['collisions_at_fault']} / {result['collisions_not_at_fault']} "
        f"in {n} episodes |"
    )
    lines.append(
        f"| right-of-way violations (entered ahead of a priority car under {YIELD_GAP:g} s away) | "
        f"{result['right_of_way_violations']} in {n} episodes |"
    )
    per_hour, per_km = result["collisions_per_hour"], result["collisions_per_1000_km"]
    lines.append(f"| collisions per hour / per 1,000 km | {per_hour:.2f} / {per_km:.1f} |")
    weights = result["weights"]
    lines += ["", "| paper, Table III | value | weight |", "|---|---|---|"]
    for key in INDICATORS:
        lines.append(f"| {LABELS[key]} | {result['indicators'][key]:.4f} | {weights[key]:.4f} |")
    lines.append(f"| **total (weighted)** | **{result['total']:.4f}** | |")
    lines += ["", "| more | value |", "|---|---|"]
    sub = result["subscores"]
    lines.append(f"| TTC within bound (>= {scores.TTC_BOUND:g} s), share of steps | {sub['ttc_within_bound']:.4f} |")
    lines.append(
        f"| efficiency against each lane's limit (eq. 4, the paper's) / against the arm's limit | "
        f"{result['indicators']['efficiency']:.4f} / {result['efficiency_arm_limit']:.4f} |"
    )
    lines.append(
        f"| mean travel speed / time of the arrived episodes | {result['mean_travel_speed']:.2f} m/s / "
        f"{result['mean_travel_time']:.1f} s |"
    )
    lines.append(f"| collisions per episode | {result['collisions_per_episode']:.3f} ({result['collisions']} in total) |")
    lines.append(f"| safety-layer interventions per episode | {result['safety_interventions_per_episode']:.2f} |")
    lines.append(f"| mean episode return (training reward) | {result['mean_return']:.2f} |")
    lines.append(f"| mean episode length | {result['mean_episode_steps']:.1f} steps, {result['mean_episode_time']:.1f} s |")
    lines.append(f"| episodes / total steps | {n} / {result['total_steps']} |")
    if "behaviour" in result:
        lines += ["", "| behaviour score | value |", "|---|---|"]
        lines += [f"| {label} | {format_value(result['behaviour'][key], unit)} |" for key, label, unit in BEHAVIOUR_LABELS]
    return "\n".join(lines) + "\n"


#: (key, label, unit) of the behaviour scores, in table order
BEHAVIOUR_LABELS = (
    ("abs_lane_offset", "mean abs. lane offset", "m"),
    ("abs_heading_error_deg", "mean abs. heading error", "deg"),
    ("out_of_lane_share", "time out of lane", "%"),
    ("following_share", "time following a leader", "%"),
    ("headway_median", "time headway, median", "s"),
    ("headway_p10", "time headway, 10th percentile", "s"),
    ("headway_below_1s_share", "headway under 1 s (of following time)", "%"),
    ("speed_tracking_rmse", "speed-tracking error of the leader (RMS)", "m/s"),
    ("ttc_p5", "TTC, 5th percentile", "s"),
    ("ttc_median", "TTC, median", "s"),
    ("ttc_below_3s_share", "time with TTC under 3 s", "%"),
    ("lane_changes_per_episode", "lane changes per episode", ""),
    ("entry_gap_p5", "gap taken at a give-way entry with a priority car coming, 5th percentile", "s"),
    ("entry_gap_median", "gap taken at a give-way entry, median", "s"),
    ("entry_gaps_under_3s_share", "give-way entries taken under 3 s (a violation: under 2 s)", "%"),
)


def format_value(value: float | None, unit: str) -> str:
    if value is None:
        return "-"
    if unit == "%":
        return f"{100 * value:.1f}%"
    return f"{value:.2f}{' ' + unit if unit else ''}"
