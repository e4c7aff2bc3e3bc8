"""Constrained RL (agents.lagrangian): the step cost, the penalised reward, the multiplier's update, its history, resume."""

import json

import gymnasium as gym
import numpy as np
import pytest
from helpers import train_run

from agents import runconfig, train
from agents.lagrangian import HISTORY_FILE, LagrangianConfig, LagrangianCost, Multiplier, resumed_multiplier, step_cost
from sumo_env.errors import ConfigError
from sumo_env.scenarios import load_scenario


def test_a_step_costs_one_per_safety_event():
    assert step_cost({"collided": False}) == 0.0
    assert step_cost({"collided": True, "collision_at_fault": True}) == 1.0
    assert step_cost({"collided": True, "collision_at_fault": False}) == 0.0  # not the ego's doing
    assert step_cost({"collided": True, "collision_at_fault": True, "right_of_way_violation": True}) == 2.0


def test_a_yield_gap_margin_costs_entries_the_evaluation_lets_pass_and_is_range_checked():
    taken = {"collided": False, "right_of_way_violation": False, "right_of_way_gap": 2.5}
    assert step_cost(taken) == 0.0  # the evaluation's rule: 2.5 s is no violation
    assert step_cost(taken, yield_gap=3.0) == 1.0
    assert step_cost({**taken, "right_of_way_gap": 3.0}, yield_gap=3.0) == 0.0
    assert step_cost({"collided": False, "right_of_way_violation": True, "right_of_way_gap": 1.0}, yield_gap=3.0) == 1.0
    assert step_cost({"collided": False}, yield_gap=3.0) == 0.0  # no entry this step (no gap read)
    env = LagrangianCost(_Gap(2.5), LagrangianConfig(multiplier_init=1.0, cost_scale=10.0, yield_gap=3.0))
    env.reset()
    _, reward, *_, info = env.step(np.zeros(2, dtype=np.float32))
    assert info["cost"] == 1.0 and reward == -10.0
    for bad in (1.5, 7.0, float("nan")):
        with pytest.raises(ConfigError, match="yield_gap must be"):
            LagrangianConfig(yield_gap=bad)


class _Gap(gym.Env):
    """One step that enters ahead of a priority vehicle ``gap`` s away (no violation under the evaluation's rule)."""

    observation_space = gym.spaces.Box(-1, 1, (1,))
    action_space = gym.spaces.Box(-1, 1, (2,))

    def __init__(self, gap):
        self.gap = gap

    def reset(self, seed=None, options=None):
        return np.zeros(1, dtype=np.float32), {}

    def step(self, action):
        info = {"collided": False, "right_of_way_violation": False, "right_of_way_gap": self.gap}
        return np.zeros(1, dtype=np.float32), 0.0, True, False, info


class _OneCollision(gym.Env):
    observation_space = gym.spaces.Box(-1, 1, (1,))
    action_space = gym.spaces.Box(-1, 1, (2,))

    def reset(self, *, seed=None, options=None):
        return np.zeros(1, np.float32), {}

    def step(self, action):
        return np.zeros(1, np.float32), 1.0, True, False, {"collided": True, "collision_at_fault": True}


def test_the_reward_is_charged_the_multiplier_times_the_scale_per_event():
    env = LagrangianCost(_OneCollision(), LagrangianConfig(multiplier_init=0.5, cost_scale=100.0))
    env.reset()
    _obs, reward, *_rest, info = env.step(np.zeros(2, np.float32))
    assert info["cost"] == 1.0 and reward == pytest.approx(1.0 - 50.0)
    env.multiplier = 0.0  # what the update sets in every env
    assert env.step(np.zeros(2, np.float32))[1] == pytest.approx(1.0)


class _Approach(gym.Env):
    """An ego closing on a car ahead: TTC per step from ``ttcs`` at 5 m/s, the last step a collision if ``crash``."""

    observation_space = gym.spaces.Box(-1, 1, (1,))
    action_space = gym.spaces.Box(-1, 1, (2,))

    def __init__(self, ttcs, crash=False, speed=5.0):
        self.ttcs, self.crash, self.speed = ttcs, crash, speed

    def reset(self, *, seed=None, options=None):
        self.t = 0
        return np.zeros(1, np.float32), {}

    def step(self, action):
        ttc = self.ttcs[self.t]
        self.t += 1
        end = self.t == len(self.ttcs)
        collided = self.crash and end
        info = {
            "collided": collided,
            "collision_at_fault": True if collided else None,
            "ttc": 0.0 if collided else ttc,
            "speed": self.speed,
        }
        return np.zeros(1, np.float32), 0.0, end, False, info


def _costs(env):
    env.reset()
    costs, done = [], False
    while not done:
        *_head, terminated, truncated, info = env.step(np.zeros(2, np.float32))
        costs.append(info["cost"])
        done = terminated or truncated
    return costs


def test_a_near_miss_costs_once_per_approach_and_only_when_asked():
    config = LagrangianConfig(near_miss_cost=0.5, near_miss_ttc=1.5)
    # under the bound for three steps, back above it, under it again: two approaches, two near misses
    assert _costs(LagrangianCost(_Approach([5.0, 1.4, 1.0, 1.2, 3.0, 1.0, 4.0]), config)) == [0, 0.5, 0, 0, 0, 0.5, 0]
    # an approach that ends in a collision: the near miss, then the collision
    assert _costs(LagrangianCost(_Approach([3.0, 1.0, 0.5], crash=True), config)) == [0, 0.5, 1.0]
    # a standing ego that a car closes on is not the one nearly colliding
    assert _costs(LagrangianCost(_Approach([1.0, 0.5], speed=0.2), config)) == [0, 0]
    # a new episode starts clear: an approach under way at the end of the last one does not carry over
    env = LagrangianCost(_Approach([1.0, 1.0]), config)
    assert _costs(env) == [0.5, 0] and _costs(env) == [0.5, 0]
    # off by default: the collision-and-violation cost of before
    assert _costs(LagrangianCost(_Approach([3.0, 1.0, 0.5], crash=True), LagrangianConfig())) == [0, 0, 1.0]


@pytest.mark.parametrize(
    "content, match",
    [
        ("lagrangian: {cost_limit: -1}\n", "cost_limit"),
        ("lagrangian: {near_miss_cost: -1}\n", "near_miss_cost"),
        ("lagrangian: {near_miss_ttc: 0}\n", "near_miss_ttc"),
        ("lagrangian: {multiplier_lr: 0}\n", "multiplier_lr"),
        ("lagrangian: {budget: 1}\n", "unknown option lagrangian.budget"),
        ("lagrangian: {cost_scale: .nan}\n", "finite"),
        ("lagrangian: {multiplier_kp: -1}\n", "multiplier_kp and multiplier_kd must be in"),
        ("lagrangian: {multiplier_kd: 100000}\n", "multiplier_kp and multiplier_kd must be in"),
        ("lagrangian: {pid_ema: 1.0}\n", "pid_ema must be in"),
        ("lagrangian: {pid_delay: 0}\n", "pid_delay in"),
        ("lagrangian: {pid_delay: 2.5}\n", "pid_delay"),
        ("lagrangian: {min_success: 1.0}\n", "min_success must be in"),
        ("lagrangian: {min_success: -0.1}\n", "min_success must be in"),
        ("lagrangian: {success_lr: 0}\n", "success_lr in"),
        ("lagrangian: {max_success_multiplier: 0}\n", "max_success_multiplier in"),
        ("lagrangian: {min_success: yes}\n", "min_success"),
    ],
)
def test_bad_lagrangian_sections_are_one_line_errors(tmp_path, content, match):
    path = tmp_path / "c.yml"
    path.write_text(content)
    with pytest.raises(ConfigError, match=match):
        runconfig.build("ppo", "sumo", load_scenario("tiny"), path)


def test_training_updates_the_multiplier_records_it_and_resume_continues_from_it(tmp_path):
    config = tmp_path / "lag.yml"
    # a budget of 0 with a large step: any episode with an event moves the multiplier up at once
    config.write_text("hyperparams: {n_steps: 128}\nlagrangian: {cost_limit: 0.0, multiplier_init: 0.0, multiplier_lr: 5.0}\n")
    run = train_run(tmp_path, "ppo", "--config", str(config), steps=512)
    history = json.loads((run / HISTORY_FILE).read_text())
    assert len(history["history"]) >= 1 and all(h["multiplier"] >= 0.0 for h in history["history"])
    assert history["multiplier"] == history["history"][-1]["multiplier"]
    assert history["pid"]["integral"] == history["multiplier"]  # no PID gains: the plain update's value
    saved = runconfig.load(run)
    assert saved.lagrangian == LagrangianConfig(cost_limit=0.0, multiplier_init=0.0, multiplier_lr=5.0)
    before = len(history["history"])
    assert train.main(["--resume", str(run), "--total-timesteps", "768", "--no-progress"]) == 0
    assert len(json.loads((run / HISTORY_FILE).read_text())["history"]) > before


def test_an_off_policy_multiplier_steps_once_per_update_interval_not_once_per_episode(tmp_path, monkeypatch):
    import agents.lagrangian as lagrangian

    monkeypatch.setattr(lagrangian, "OFF_POLICY_UPDATE_STEPS", 300)
    config = tmp_path / "lag.yml"
    config.write_text("lagrangian: {cost_limit: 0.0, multiplier_init: 0.0, multiplier_lr: 5.0}\n")
    run = train_run(tmp_path, "ddpg", "--config", str(config), steps=1000)
    steps = [h["steps"] for h in json.loads((run / HISTORY_FILE).read_text())["history"]]
    assert 1 <= len(steps) <= 1000 // 300
    assert all(b - a >= 300 for a, b in zip(steps, steps[1:], strict=False))
    assert sum(h["episodes"] for h in json.loads((run / HISTORY_FILE).read_text())["history"]) > len(steps)


def test_the_pid_multiplier_without_gains_is_the_plain_gradient_step():
    config = LagrangianConfig(cost_limit=0.01, multiplier_init=0.5, multiplier_lr=0.2, max_multiplier=3.0)
    rule, plain = Multiplier(config), 0.5
    for cost in (0.3, 0.0, 0.05, 0.0, 0.0, 0.0, 0.0, 20.0, 0.02):
        plain = float(np.clip(plain + 0.2 * (cost - 0.01), 0.0, 3.0))
        assert rule.update(cost) == pytest.approx(plain)
    assert rule.value == 3.0  # the bound holds


def test_the_pid_terms_answer_the_cost_now_and_its_rise():
    base = {"cost_limit": 0.1, "multiplier_init": 1.0, "multiplier_lr": 0.1, "pid_ema": 0.5, "pid_delay": 2}
    plain, p, d = (
        Multiplier(LagrangianConfig(**base, **gains)) for gains in ({}, {"multiplier_kp": 4.0}, {"multiplier_kd": 4.0})
    )
    assert p.update(0.5) > plain.update(0.5) + 0.5  # above the budget: the proportional term adds at once
    d.update(0.5)
    assert d.value > plain.value  # the cost rose from 0
    for _ in range(20):  # long under the budget: the proportional term pulls below the integral, never below 0
        for rule in (plain, p, d):
            rule.update(0.0)
    assert p.value < plain.value and p.value >= 0.0
    assert d.value == pytest.approx(plain.value)  # a falling cost adds nothing


def test_the_pid_state_resumes_the_same_update(tmp_path):
    config = LagrangianConfig(multiplier_kp=5.0, multiplier_kd=3.0, pid_delay=3)
    costs = [0.4, 0.1, 0.3, 0.0, 0.2, 0.6, 0.0, 0.05]
    whole = Multiplier(config)
    expected = [whole.update(c) for c in costs]
    first = Multiplier(config)
    for c in costs[:4]:
        first.update(c)
    (tmp_path / HISTORY_FILE).write_text(json.dumps({"multiplier": first.value, "pid": first.state(), "history": []}))
    second = resumed_multiplier(tmp_path, config)
    assert [second.update(c) for c in costs[4:]] == pytest.approx(expected[4:])
    # a history written before the PID terms: its multiplier is the integral
    (tmp_path / HISTORY_FILE).write_text(json.dumps({"multiplier": 2.5, "history": []}))
    old = resumed_multiplier(tmp_path, LagrangianConfig(multiplier_lr=1.0))
    assert old.value == old.integral == 2.5 and old.update(0.51) == pytest.approx(3.0)
    assert resumed_multiplier(tmp_path / "none", config).value == config.multiplier_init
    bare = {"multiplier": 1.0, "pid": {"integral": 1.0, "costs": []}, "history": []}
    (tmp_path / HISTORY_FILE).write_text(json.dumps(bare))
    assert resumed_multiplier(tmp_path, config).update(0.01) >= 0.0  # an empty cost memory starts from 0
    (tmp_path / HISTORY_FILE).write_text(json.dumps({"multiplier": 2.5, "pid": [1, 2], "history": []}))
    with pytest.raises(ConfigError, match="not a multiplier history written by train"):
        resumed_multiplier(tmp_path, config)


class _Arrive(gym.Env):
    """One-step episodes that end at the exit (``arrive``) or short of it."""

    observation_space = gym.spaces.Box(-1, 1, (1,))
    action_space = gym.spaces.Box(-1, 1, (2,))

    def __init__(self, arrive=True):
        self.arrive = arrive

    def reset(self, *, seed=None, options=None):
        return np.zeros(1, np.float32), {}

    def step(self, action):
        return np.zeros(1, np.float32), 1.0, True, False, {"collided": False, "is_success": self.arrive}


def test_the_success_floor_pays_an_arrival_its_multiplier_and_nothing_else():
    env = LagrangianCost(_Arrive(), LagrangianConfig(min_success=0.9, cost_scale=100.0, multiplier_init=0.0))
    env.reset()
    assert env.step(np.zeros(2, np.float32))[1] == 1.0  # the arrival multiplier starts at 0
    env.success_multiplier = 0.5  # what the update sets in every env
    assert env.step(np.zeros(2, np.float32))[1] == pytest.approx(1.0 + 50.0)
    short = LagrangianCost(_Arrive(arrive=False), LagrangianConfig(min_success=0.9, multiplier_init=0.0))
    short.success_multiplier = 0.5
    short.reset()
    assert short.step(np.zeros(2, np.float32))[1] == 1.0  # an episode short of the exit earns no bonus


def test_the_arrival_multiplier_rises_below_the_floor_falls_above_it_and_resumes(tmp_path):
    config = LagrangianConfig(min_success=0.9, success_lr=1.0, max_success_multiplier=0.5, multiplier_init=0.5)
    rule = Multiplier(config)
    assert rule.success == 0.0
    rule.update(0.0, 0.6)
    assert rule.success == pytest.approx(0.3)  # 0.3 under the floor, step 1.0
    rule.update(0.0, 0.0)
    assert rule.success == 0.5  # its bound
    (tmp_path / HISTORY_FILE).write_text(json.dumps({"multiplier": rule.value, "pid": rule.state(), "history": []}))
    resumed = resumed_multiplier(tmp_path, config)
    assert resumed.success == 0.5
    for _ in range(10):  # arriving well above the floor brings it back to 0, never below
        resumed.update(0.0, 1.0)
    assert resumed.success == 0.0
    assert resumed.value == pytest.approx(rule.value - 10 * config.multiplier_lr * config.cost_limit)  # the cost's own step
    plain = Multiplier(LagrangianConfig())
    plain.update(0.0, 0.0)
    assert plain.success == 0.0  # no floor: no arrival multiplier, whatever the share


def test_training_with_a_success_floor_records_the_arrival_multiplier(tmp_path):
    config = tmp_path / "floor.yml"
    # each rollout's share of arrivals steps the arrival multiplier, from 0, by success_lr per unit under the floor
    config.write_text("hyperparams: {n_steps: 128}\nlagrangian: {min_success: 0.99, success_lr: 2.0}\n")
    run = train_run(tmp_path, "ppo", "--config", str(config), steps=512)
    data = json.loads((run / HISTORY_FILE).read_text())
    rows = data["history"]
    assert rows and all(0.0 <= r["success_rate"] <= 1.0 for r in rows)
    expected = 0.0
    for r in rows:
        expected = min(3.0, max(0.0, expected + 2.0 * (0.99 - r["success_rate"])))
        assert r["success_multiplier"] == pytest.approx(expected)
    assert data["pid"]["success_multiplier"] == rows[-1]["success_multiplier"]
