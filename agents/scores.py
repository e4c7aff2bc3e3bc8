"""The headline driving score: finishing the route safely, then driving it well. Defined here only.

The paper's Table III total (eq. 13 and the AHP weights) is reproduced exactly elsewhere
(:mod:`agents.metrics`, :mod:`agents.ahp`), but it cannot tell a good driver from one that
never moves: collision and lane-centering carry 76% of its weight and nothing in it rewards
arriving. The driving score is built the way the field's closed-loop benchmarks build theirs:

* **CARLA leaderboard** (driving score = route completion x infraction penalty): an episode
  is worth the share of its route it completes; a time-out or a stop short of the exit
  completes only part of it.
* **nuPlan closed-loop score / NAVSIM PDM score** (multipliers for "no at-fault collision"
  and "drivable-area compliance", times a weighted average of "TTC within bound", "ego
  progress" and "comfort"): an at-fault collision or leaving the road zeroes the episode;
  a collision the ego did not cause (it was standing, or was run into:
  :func:`sumo_env.frame.collision_at_fault`) does not, though the episode ends there.

Per episode::

    driving score = route completion x [no at-fault collision] x [no right-of-way violation]
                    x [stayed on the road] x [made progress] x 0.60 ^ (collisions not at fault)
                    x (5 efficiency + 5 TTC-within-bound + 2 comfort + 1 energy + 1 lane-centering) / 14

* **Infractions** multiply the score (:data:`INFRACTION_PENALTIES`), CARLA's way for a
  collision the ego did not cause (its leaderboard's "collision with a vehicle", 0.60: the
  episode still ends and is penalised), nuPlan's way for the ego's own faults (multiplier 0): an
  at-fault collision, and a **right-of-way violation**, entering a conflict area it must give
  way in while a priority vehicle is under :data:`sumo_env.frame.YIELD_GAP` seconds away
  (:func:`sumo_env.frame.right_of_way_violation`): it forces a car with the right of way to
  brake or hit, and an episode is a single crossing whose task is to give way. CARLA's red-light
  multiplier (0.70) was tried first: measured on test families 0-3, the scripted driver that never
  gives way then still out-scored the honest one that does (0.886 against 0.874), since most of
  its entries are no violation and each spares it a wait; at 0 a violating episode scores below
  the same crossing given way, whatever the wait cost. A collision where the ego had to give way
  is at fault whoever struck whom (:func:`sumo_env.frame.collision_at_fault`).

with every sub-score in [0, 1]: route completion = progress along the route / its length
(1 on arrival); TTC within bound = the share of steps with TTC >= :data:`TTC_BOUND`
(NAVSIM's TTC term is a per-horizon bound); efficiency, comfort, energy and
lane-centering = the episode means of the paper's per-step terms (eq. 4-5, 6-8, 10, 1),
the same as Table III's columns. "Made progress" is nuPlan's "ego is making progress"
multiplier: an episode that completes less than :data:`MIN_PROGRESS` of its route scores 0.
The weights follow NAVSIM's 5 / 5 / 2 (ego progress /
TTC / comfort; efficiency is this task's progress rate) with the paper's two other
indicators at 1 each. The score averages over episodes (each weighs the same). A driver
that never moves (or rolls a few metres, then stops for good) scores 0.
"""

from __future__ import annotations

from collections.abc import Mapping

#: Weights of the sub-scores in the weighted average.
WEIGHTS = {"efficiency": 5.0, "ttc_within_bound": 5.0, "comfort": 2.0, "energy": 1.0, "lane_centering": 1.0}
#: A step's TTC is "within bound" at or above this (s).
TTC_BOUND = 1.5
#: The score's multiplier per infraction: a collision the ego did not cause (CARLA's "collision with a vehicle"),
#: a right-of-way violation (the ego's own fault, as an at-fault collision: nuPlan's multiplier 0; module docstring).
INFRACTION_PENALTIES = {"collision_not_at_fault": 0.60, "right_of_way_violation": 0.0}
#: nuPlan's "ego is making progress" threshold: the share of the route an episode must complete to score at all.
MIN_PROGRESS = 0.2


#: The env's per-step reward terms (``info["rewards"]``) behind the paper's indicators, by indicator.
STEP_TERMS = {"lane_centering": "lane_centering", "efficient": "efficiency", "comfort": "comfort", "energy": "energy"}


def route_completion(progress: float, route_length: float) -> float:
    """The share of the route driven, in [0, 1] (0 for a route of no length)."""
    return min(1.0, max(0.0, progress / route_length)) if route_length > 0 else 0.0


def weighted_average(subscores: Mapping[str, float]) -> float:
    """The weighted average of :data:`WEIGHTS` over ``subscores`` (each in [0, 1])."""
    return sum(WEIGHTS[k] * float(subscores[k]) for k in WEIGHTS) / sum(WEIGHTS.values())


def infraction_penalty(collisions_not_at_fault: int = 0, right_of_way_violations: int = 0) -> float:
    """The product of :data:`INFRACTION_PENALTIES` over an episode's infractions (1 without any)."""
    return (
        INFRACTION_PENALTIES["collision_not_at_fault"] ** collisions_not_at_fault
        * INFRACTION_PENALTIES["right_of_way_violation"] ** right_of_way_violations
    )


def driving_score(
    route_completion: float,
    at_fault_collision: bool,
    off_road: bool,
    subscores: Mapping[str, float],
    collisions_not_at_fault: int = 0,
    right_of_way_violations: int = 0,
) -> float:
    """One episode's driving score (module docstring)."""
    if at_fault_collision or off_road or route_completion < MIN_PROGRESS:
        return 0.0
    penalty = infraction_penalty(collisions_not_at_fault, right_of_way_violations)
    return min(1.0, max(0.0, route_completion)) * penalty * weighted_average(subscores)


def step_quality(rewards: Mapping[str, float], ttc: float) -> float:
    """The weighted average of one step's sub-scores (the quality the driving score averages over an episode)."""
    subscores = {indicator: float(rewards[term]) for term, indicator in STEP_TERMS.items()}
    subscores["lane_centering"] = max(0.0, subscores["lane_centering"])
    return weighted_average({**subscores, "ttc_within_bound": 1.0 if ttc >= TTC_BOUND else 0.0})
