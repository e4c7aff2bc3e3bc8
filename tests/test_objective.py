"""The driving-score objective (agents.objective): its return tracks the episode's driving score."""

import gymnasium as gym
import numpy as np
import pytest

from agents import runconfig, scores
from agents.objective import COLLISION_COST, REFERENCE_STEPS, DrivingScoreReward
from sumo_env.errors import ConfigError
from sumo_env.scenarios import load_scenario

PERFECT = {"efficient": 1.0, "comfort": 1.0, "energy": 1.0, "lane_centering": 1.0}


class _Scripted(gym.Env):
    """Replays a list of (progress, rewards, ttc, collided, at_fault, arrived[, right-of-way violation[, off road]]) steps
    on a 100 m route."""

    observation_space = gym.spaces.Box(-1, 1, (1,))
    action_space = gym.spaces.Box(-1, 1, (2,))

    def __init__(self, steps):
        self.steps, self.k = steps, 0

    def reset(self, *, seed=None, options=None):
        self.k = 0
        return np.zeros(1, np.float32), {"progress": 0.0, "route_length": 100.0}

    def step(self, action):
        progress, rewards, ttc, collided, at_fault, arrived, *extra = self.steps[self.k]
        violation, off_road = (list(extra) + [False, False])[:2]
        self.k += 1
        info = {
            "progress": progress,
            "route_length": 100.0,
            "rewards": rewards,
            "ttc": ttc,
            "collided": collided,
            "collision_at_fault": at_fault,
            "is_success": arrived and not collided,
            "right_of_way_violation": bool(violation),
            "off_road": bool(off_road),
        }
        done = collided or arrived or off_road or self.k == len(self.steps)
        return np.zeros(1, np.float32), -99.0, done, False, info


def _return(steps):
    env = DrivingScoreReward(_Scripted(steps))
    env.reset()
    total, done = 0.0, False
    while not done:
        _, reward, terminated, truncated, _ = env.step(np.zeros(2, np.float32))
        total, done = total + reward, terminated or truncated
    return total


def test_a_perfect_arrival_returns_the_route_completed():
    steps = [(25.0 * (k + 1), PERFECT, 10.0, False, False, k == 3) for k in range(4)]
    assert _return(steps) == pytest.approx(1.0)


def test_each_step_costs_its_quality_loss_and_an_at_fault_collision_costs_an_episode():
    slow = {**PERFECT, "efficient": 0.0}
    loss = (1.0 - scores.step_quality(slow, 10.0)) / REFERENCE_STEPS
    assert _return([(50.0, slow, 10.0, False, False, False), (100.0, slow, 10.0, False, False, True)]) == pytest.approx(
        1.0 - 2 * loss
    )
    crash = [(50.0, PERFECT, 10.0, False, False, False), (60.0, PERFECT, 0.0, True, True, False)]
    ttc_loss = (1.0 - scores.step_quality(PERFECT, 0.0)) / REFERENCE_STEPS
    assert _return(crash) == pytest.approx(0.6 - ttc_loss - COLLISION_COST)
    rear_ended = [(50.0, PERFECT, 10.0, False, False, False), (50.0, PERFECT, 10.0, True, False, False)]
    assert _return(rear_ended) == pytest.approx(0.5 - 0.4)  # not at fault: what its 0.60 multiplier takes


def test_standing_still_has_a_negative_return():
    standing = {**PERFECT, "efficient": 0.0}
    assert _return([(0.0, standing, 10.0, False, False, False)] * 20) < 0.0


def test_an_unknown_objective_is_refused():
    with pytest.raises(ConfigError, match="objective must be one of"):
        runconfig.build("ppo", "sumo", load_scenario("tiny"), {"objective": "speed"})


def test_a_right_of_way_violation_costs_what_its_multiplier_takes_from_an_episode():
    clean = [(50.0, PERFECT, 10.0, False, False, False), (100.0, PERFECT, 10.0, False, False, True)]
    violated = [(50.0, PERFECT, 10.0, False, False, False, True), (100.0, PERFECT, 10.0, False, False, True)]
    assert _return(clean) - _return(violated) == pytest.approx(1.0 - scores.INFRACTION_PENALTIES["right_of_way_violation"])


def test_leaving_the_road_costs_an_episode_as_an_at_fault_collision_does():
    off = [(50.0, PERFECT, 10.0, False, False, False), (60.0, PERFECT, 10.0, False, False, False, False, True)]
    assert _return(off) == pytest.approx(0.6 - COLLISION_COST)
    # run into while leaving the road: the episode is zeroed once, not charged for the collision on top
    both = [(50.0, PERFECT, 10.0, False, False, False), (60.0, PERFECT, 10.0, True, False, False, False, True)]
    assert _return(both) == pytest.approx(0.6 - COLLISION_COST)
