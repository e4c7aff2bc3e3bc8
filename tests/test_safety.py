"""The safety layer (agents.safety): its TTC prediction by hand, what it replaces, and what it keeps."""

import math

import gymnasium as gym
import numpy as np
import pytest
from fakes import FakeBackend

from agents.safety import FALLBACKS, SafetyLayer, predicted_ttc
from sumo_env.env import DrivingEnv


def _obs(rows, ego_speed=10.0):
    """A Table I observation in ego coordinates (positions / 150, speeds / 20) with the given neighbour rows."""
    obs = np.zeros((9, 7), dtype=np.float32)
    obs[0, :5] = [1.0, 0.0, 0.0, ego_speed / 20.0, 0.0]
    for i, (x, y, dvx, dvy) in enumerate(rows, 1):
        obs[i, :5] = [1.0, x / 150.0, y / 150.0, dvx / 20.0, dvy / 20.0]
    return obs


def test_a_standing_car_ahead_is_met_when_the_gap_closes_to_the_clearance():
    # 20 m ahead, standing (relative speed -10 m/s); the ego keeps 10 m/s: 15 m driven at 1.5 s leaves 5 m < 6 m
    obs = _obs([(20.0, 0.0, -10.0, 0.0)])
    assert predicted_ttc(obs, 0.0, 150.0, 20.0, 1) == pytest.approx(1.5)
    assert math.isinf(predicted_ttc(obs, -1.0, 150.0, 20.0, 1))  # braking at 6 m/s^2 stops 11.7 m short
    assert math.isinf(predicted_ttc(_obs([(20.0, 3.5, -10.0, 0.0)]), 0.0, 150.0, 20.0, 1))  # the next lane: no conflict


def test_the_ego_turning_meets_a_car_ahead_around_the_curve():
    # on a ring of radius 20 m turning left: a standing car 12 m along the arc ahead sits at (11.3, 3.5) in the ego frame
    turn = 12.0 / 20.0
    car = (20.0 * math.sin(turn), 20.0 * (1 - math.cos(turn)), -10.0, 0.0)
    assert math.isinf(predicted_ttc(_obs([car]), 0.0, 150.0, 20.0, 1))  # a straight prediction misses it
    assert predicted_ttc(_obs([car]), 0.0, 150.0, 20.0, 1, curvature=1 / 20.0) < 1.0


def test_the_layer_replaces_an_unsafe_throttle_and_counts_it():
    env = SafetyLayer(DrivingEnv(backend=FakeBackend(start_speed=10.0, leader_gap=12.0, leader_speed=0.0)))
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([1.0, 0.3], dtype=np.float32))
    assert info["safety_replaced"] and info["safety_interventions"] == 1
    sent, replaced = env.inspect(np.array([1.0, 0.3], dtype=np.float32))
    assert replaced and sent[0] in FALLBACKS and sent[1] == pytest.approx(0.3)  # the steering is kept


def test_a_safe_action_passes_unchanged():
    env = SafetyLayer(DrivingEnv(backend=FakeBackend(start_speed=5.0, leader_gap=None)))
    env.reset(seed=0)
    action = np.array([0.4, -0.2], dtype=np.float32)
    sent, replaced = env.inspect(action)
    assert not replaced and np.array_equal(sent, action)


def test_the_layer_needs_ego_coordinates():
    from sumo_env.errors import ConfigError

    with pytest.raises(ConfigError, match="ego coordinates"):
        SafetyLayer(DrivingEnv(backend=FakeBackend(), coordinates="absolute"))
    with pytest.raises(ConfigError, match="replaces accelerations"):
        SafetyLayer(DrivingEnv(backend=FakeBackend(), throttle_mode="target"))


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_the_layer_runs_on_both_backends(backend):
    from agents.envs import make_env

    env = make_env(backend, "roundabout", safety_layer=True)
    try:
        assert isinstance(env, gym.Wrapper)
        obs, info = env.reset(seed=0)
        assert info["safety_interventions"] == 0
        obs, *_, info = env.step(np.array([1.0, 0.0], dtype=np.float32))
        assert "safety_replaced" in info
    finally:
        env.close()


def test_an_evaluation_with_the_layer_records_its_settings(tmp_path):
    import json

    from agents import evaluate

    out = tmp_path / "e"
    assert (
        evaluate.main(
            [
                "--controller",
                "lane-follower",
                "--scenario",
                "tiny",
                "--episodes",
                "1",
                "--safety-layer",
                "on",
                "--out",
                str(out),
                "--no-progress",
                "--plots",
                "0",
            ]
        )
        == 0
    )
    result = json.loads((out / "eval.json").read_text())
    assert result["safety_layer"] is True
    assert result["safety_layer_settings"]["horizon_s"] == 3.0 and result["safety_layer_settings"]["ttc_threshold_s"] == 2.0


def test_the_intervention_cost_charges_replaced_actions_only():
    from agents.safety import InterventionCost

    env = InterventionCost(
        SafetyLayer(DrivingEnv(backend=FakeBackend(start_speed=10.0, leader_gap=12.0, leader_speed=0.0))), 0.25
    )
    plain = SafetyLayer(DrivingEnv(backend=FakeBackend(start_speed=10.0, leader_gap=12.0, leader_speed=0.0)))
    env.reset(seed=0)
    plain.reset(seed=0)
    unsafe = np.array([1.0, 0.0], dtype=np.float32)
    _, charged, *_, info = env.step(unsafe)
    _, reward, *_ = plain.step(unsafe)
    assert info["safety_replaced"] and charged == pytest.approx(reward - 0.25)


def test_a_safety_penalty_needs_the_layer_and_a_sane_value():
    from agents import runconfig
    from sumo_env.errors import ConfigError
    from sumo_env.scenarios import load_scenario

    tiny = load_scenario("tiny")
    with pytest.raises(ConfigError, match="needs safety_layer: true"):
        runconfig.build("ppo", "sumo", tiny, {"safety_penalty": 0.01})
    with pytest.raises(ConfigError, match=r"safety_penalty must be in \[0, 100\]"):
        runconfig.build("ppo", "sumo", tiny, {"safety_layer": True, "safety_penalty": -1.0})
    with pytest.raises(ConfigError, match="safety_penalty"):
        runconfig.build("ppo", "sumo", tiny, {"safety_layer": True, "safety_penalty": "high"})
    config = runconfig.build("ppo", "sumo", tiny, {"safety_layer": True, "safety_penalty": 0.01})
    assert config.safety_penalty == 0.01
