"""Each reward term against values computed by hand from the paper's equations 1-12."""

import math

import numpy as np
import pytest

from sumo_env import reward
from sumo_env.config import RewardConfig
from sumo_env.frame import EgoState, Frame


def test_lane_centering_eq1():
    # 1 - (0.875 / 1.75)^2 = 1 - 0.25 = 0.75
    assert reward.lane_centering_reward(0.875, 3.5) == pytest.approx(0.75)
    assert reward.lane_centering_reward(0.0, 3.5) == 1.0
    assert reward.lane_centering_reward(-1.75, 3.5) == pytest.approx(0.0)  # at the lane edge


def test_lane_centering_is_clipped_at_minus_one():
    assert reward.lane_centering_reward(3.5, 3.5) == -1.0  # eq. 1 gives -3 one lane width off


def test_ttc_eq2():
    assert reward.ttc_reward(6.0) == pytest.approx(0.5)  # 1 - 3/6
    assert reward.ttc_reward(3.0) == pytest.approx(0.0)
    assert reward.ttc_reward(1.5) == pytest.approx(-1.0)


def test_ttc_choices_no_conflict_and_floor():
    assert reward.ttc_reward(math.inf) == 1.0
    assert reward.ttc_reward(0.5) == pytest.approx(-5.0)  # 1 - 3/0.5, exactly the default floor
    assert reward.ttc_reward(0.1) == -5.0
    assert reward.ttc_reward(0.0) == -5.0
    assert reward.ttc_reward(0.1, floor=-2.0) == -2.0


def test_safety_eq3():
    assert reward.safety_reward(0.5, 0.75) == pytest.approx(0.7 * 0.5 + 0.3 * 0.75)


def test_efficiency_eq4_eq5():
    assert reward.efficiency_reward(5.0, 10.0, 20.0) == pytest.approx(0.5)  # eq. 4
    assert reward.efficiency_reward(10.0, 10.0, 20.0) == pytest.approx(1.0)
    assert reward.efficiency_reward(15.0, 10.0, 20.0) == pytest.approx(0.5)  # eq. 5: 1 - 5/10
    assert reward.efficiency_reward(20.0, 10.0, 20.0) == pytest.approx(0.0)
    assert reward.efficiency_reward(25.0, 10.0, 20.0) == 0.0  # clipped


def test_comfort_eq8():
    assert reward.comfort_reward(0.0, 0.0) == 1.0
    assert reward.comfort_reward(1.0, 0.6) == pytest.approx(1 - 1.6 / 4)
    assert reward.comfort_reward(2.0, 2.0) == pytest.approx(0.0)  # the largest change per step


def test_vsp_eq9():
    # v=10, a=1: 10 * (1.1 + 0.132) + 0.000302 * 1000 = 12.32 + 0.302
    assert reward.vehicle_specific_power(10.0, 1.0) == pytest.approx(12.622)
    assert reward.vehicle_specific_power(0.0, 2.0) == 0.0


def test_energy_eq10_and_clip():
    # VSP_max at 20 m/s and 3 m/s^2 by hand: 20 * (1.1 * 3 + 0.132) + 0.000302 * 20^3 = 68.64 + 2.416
    assert reward.max_vehicle_specific_power(20.0, 3.0) == pytest.approx(71.056)
    assert reward.energy_reward(17.764, 71.056) == pytest.approx(0.75)
    assert reward.energy_reward(12.622, 71.056) == pytest.approx(1 - 12.622 / 71.056)  # v = 10, a = 1 (test_vsp_eq9)
    assert reward.energy_reward(-10.0, 71.056) == 1.0  # braking costs nothing
    assert reward.energy_reward(150.0, 71.056) == 0.0


def test_arrive_eq11():
    assert reward.arrive_reward(True) == 1.0
    assert reward.arrive_reward(False) == 0.0


def _frame(**kw):
    ego = dict(
        x=0.0,
        y=0.0,
        speed=5.0,
        heading=0.0,
        acceleration=1.0,
        lane_offset=0.875,
        lane_width=3.5,
        lane_heading_difference=0.0,
        route_lane_offset=0.875,
        speed_limit=10.0,
    )
    ego.update(kw.pop("ego", {}))
    return Frame(time=1.0, ego=EgoState(**ego), **kw)


def test_total_eq12_by_hand():
    frame = _frame(ttc=6.0, arrived=True)
    vsp = reward.vehicle_specific_power(5.0, 1.0)
    terms = reward.rewards(frame, (1.0, 0.6), vsp, RewardConfig(), max_speed=20.0)
    r_safe = 0.7 * 0.5 + 0.3 * 0.75
    r_eff = 0.5
    r_comfort = 1 - 1.6 / 4
    r_energy = 1 - vsp / (20 * (3.3 + 0.132) + 0.000302 * 8000)
    expected = 0.6 * r_safe + 0.25 * r_eff + 0.1 * r_comfort + 0.05 * r_energy + 1.0
    assert terms["safe"] == pytest.approx(r_safe)
    assert terms["energy"] == pytest.approx(r_energy)
    assert terms["total"] == pytest.approx(expected)
    assert set(terms) == set(reward.TERMS)


def test_collision_gets_ttc_floor_and_optional_penalty():
    frame = _frame(ttc=10.0, collided=True, arrived=True)
    terms = reward.rewards(frame, (0.0, 0.0), 0.0, RewardConfig(collision=-10.0), max_speed=20.0)
    assert terms["ttc"] == -5.0
    assert terms["arrive"] == 0.0  # a crash is no arrival
    assert terms["collision"] == 1.0
    no_penalty = reward.rewards(frame, (0.0, 0.0), 0.0, RewardConfig(), max_speed=20.0)
    assert terms["total"] == pytest.approx(no_penalty["total"] - 10.0)


def test_weights_are_configurable():
    frame = _frame(ttc=math.inf)
    only_eff = RewardConfig(safe=0.0, efficient=1.0, comfort=0.0, energy=0.0, arrive=0.0)
    assert reward.rewards(frame, (0.0, 0.0), 0.0, only_eff, 20.0)["total"] == pytest.approx(0.5)


def test_progress_shaping_is_potential_based_by_hand():
    assert reward.progress_shaping(0.2, 0.3, 0.99) == pytest.approx(0.99 * 0.3 - 0.2)
    assert reward.progress_shaping(0.9, 0.0, 0.99) == pytest.approx(-0.9)  # the final state's potential is 0
    # over a whole episode the discounted shaping sums to -phi(start) whatever the path: the optimal policy is unchanged
    shares = [0.0, 0.1, 0.4, 0.4, 0.7, 1.0]
    gamma = 0.9
    total = sum(
        gamma**t * reward.progress_shaping(a, 0.0 if t == len(shares) - 2 else b, gamma)
        for t, (a, b) in enumerate(zip(shares, shares[1:], strict=False))
    )
    assert total == pytest.approx(-shares[0])


def test_a_right_of_way_violation_gets_the_optional_penalty_and_nothing_by_default():
    frame = _frame(ttc=10.0, right_of_way_gap=1.0)  # entered ahead of a priority car 1 s away
    terms = reward.rewards(frame, (0.0, 0.0), 0.0, RewardConfig(right_of_way=-50.0), max_speed=20.0)
    plain = reward.rewards(frame, (0.0, 0.0), 0.0, RewardConfig(), max_speed=20.0)
    assert terms["right_of_way"] == 1.0 and terms["total"] == pytest.approx(plain["total"] - 50.0)
    clear = reward.rewards(_frame(ttc=10.0, right_of_way_gap=3.0), (0.0, 0.0), 0.0, RewardConfig(right_of_way=-50.0), 20.0)
    assert clear["right_of_way"] == 0.0 and clear["total"] == pytest.approx(plain["total"])


def test_leaving_the_road_gets_the_optional_penalty_and_nothing_by_default():
    frame = _frame(ttc=10.0, off_road=True)
    terms = reward.rewards(frame, (0.0, 0.0), 0.0, RewardConfig(off_road=-100.0), max_speed=20.0)
    plain = reward.rewards(frame, (0.0, 0.0), 0.0, RewardConfig(), max_speed=20.0)
    assert terms["off_road"] == 1.0 and terms["total"] == pytest.approx(plain["total"] - 100.0)
    on_road = reward.rewards(_frame(ttc=10.0), (0.0, 0.0), 0.0, RewardConfig(off_road=-100.0), max_speed=20.0)
    assert on_road["off_road"] == 0.0 and on_road["total"] == pytest.approx(
        reward.rewards(_frame(ttc=10.0), (0.0, 0.0), 0.0, RewardConfig(), 20.0)["total"]
    )


def test_running_out_of_time_gets_the_optional_price_and_nothing_by_default():
    frame = _frame(ttc=10.0)
    priced = reward.rewards(frame, (0.0, 0.0), 0.0, RewardConfig(timeout=-100.0), 20.0, done=True, timed_out=True)
    plain = reward.rewards(frame, (0.0, 0.0), 0.0, RewardConfig(), 20.0, done=True, timed_out=True)
    assert priced["timeout"] == 1.0 and priced["total"] == pytest.approx(plain["total"] - 100.0)
    running = reward.rewards(frame, (0.0, 0.0), 0.0, RewardConfig(timeout=-100.0), 20.0)
    assert running["timeout"] == 0.0 and running["total"] == pytest.approx(
        reward.rewards(frame, (0.0, 0.0), 0.0, RewardConfig(), 20.0)["total"]
    )


def test_a_stuck_ego_removed_by_the_simulator_pays_the_time_out_price_too():
    # on SUMO a standing ego is teleported after 30 s: that episode is cut short of the exit as a time-out is
    from sumo_env.config import EnvConfig
    from sumo_env.task import EpisodeTask

    config = EnvConfig(scenario="tiny", reward={"timeout": -100.0})
    task = EpisodeTask(config, max_time=90.0)
    task.begin(_frame(ttc=10.0))
    total, terminated, truncated, info = task.score(_frame(ttc=10.0, teleported=True), np.array([0.0, 0.0]))
    assert truncated and not terminated and info["rewards"]["timeout"] == 1.0 and total < -90.0
    task.begin(_frame(ttc=10.0))
    _, _, truncated, info = task.score(_frame(ttc=10.0), np.array([0.0, 0.0]))
    assert not truncated and info["rewards"]["timeout"] == 0.0
