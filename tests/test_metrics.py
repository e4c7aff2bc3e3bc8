import math

import pytest

from agents.ahp import PAPER_WEIGHTS
from agents.compare import mean_ci, t_critical
from agents.metrics import EpisodeRecorder, aggregate, collision_score, markdown_table


def _info(collided=False, arrived=False, lc=1.0, eff=0.5, comfort=1.0, energy=0.9, speed=5.0, ttc=math.inf, time=1.0,
          offset=0.0, heading=0.0, gap=None, leader_speed=None):  # fmt: skip
    return {
        "rewards": {"lane_centering": lc, "efficient": eff, "comfort": comfort, "energy": energy},
        "collided": collided, "arrived": arrived, "speed": speed, "ttc": ttc, "time": time,
        "lane_offset": offset, "lane_width": 3.5, "heading_error": heading, "leader_gap": gap, "leader_speed": leader_speed,
    }  # fmt: skip


def test_collision_score_eq13_reads_per_thousand_steps_and_is_clipped():
    assert collision_score(0, 5000) == 1.0
    assert collision_score(1, 5000) == pytest.approx(0.8)
    assert collision_score(1.35, 5000) == pytest.approx(0.73)  # the paper's TRPO: ~1.4 collisions in its test
    assert collision_score(10, 5000) == 0.0  # eq. 13 gives -1: clipped


def test_recorder_and_aggregate():
    a = EpisodeRecorder(1, {"entry": "in0", "exit": "out2"})
    a.add(1.0, _info(lc=1.0, eff=0.4), False, False)
    a.add(2.0, _info(lc=0.5, eff=0.6, arrived=True, time=2.0), True, False)
    b = EpisodeRecorder(2, {})
    b.add(0.5, _info(lc=0.0, eff=0.2, collided=True), True, False)
    episodes = [a.finish(), b.finish()]
    assert episodes[0].success and not episodes[1].success
    result = aggregate(episodes, PAPER_WEIGHTS)
    assert result["indicators"]["lane_centering"] == pytest.approx((0.75 + 0.0) / 2)  # mean of episode means
    assert result["indicators"]["efficiency"] == pytest.approx((0.5 + 0.2) / 2)
    assert result["indicators"]["collision"] == 0.0  # 1 collision in 3 steps
    assert result["success_rate"] == 0.5 and result["collisions"] == 1 and result["total_steps"] == 3
    assert result["mean_return"] == pytest.approx(1.75)
    expected_total = sum(PAPER_WEIGHTS[k] * v for k, v in result["indicators"].items())
    assert result["total"] == pytest.approx(expected_total)
    table = markdown_table({**result, "weights": PAPER_WEIGHTS}, "t")
    assert "collision score (eq. 13)" in table and "success rate" in table


def test_driving_scores_from_hand_made_steps():
    a = EpisodeRecorder(1, {})
    steps = [
        _info(offset=0.2, heading=math.radians(2.0), gap=10.0, speed=10.0, leader_speed=8.0, ttc=5.0),
        _info(offset=0.2, heading=0.0, gap=40.0, speed=10.0, leader_speed=30.0),  # following, but not closely: no tracking
        _info(offset=1.0, heading=math.radians(-4.0), gap=5.0, speed=10.0, leader_speed=12.0, ttc=2.0),  # out of lane (> 0.85)
        _info(offset=-1.6, heading=0.0, gap=80.0, speed=10.0, leader_speed=10.0),  # crossed into the next lane; leader too far
        _info(offset=-1.5, heading=0.0, speed=0.5, gap=3.0, leader_speed=0.0, arrived=True),  # standing: not following
    ]
    for k, info in enumerate(steps):
        a.add(1.0, info, k == len(steps) - 1, False)
    samples = [a.samples]
    result = aggregate([a.finish()], PAPER_WEIGHTS, samples)
    d = result["driving"]
    assert d["abs_lane_offset"] == pytest.approx((0.2 + 0.2 + 1.0 + 1.6 + 1.5) / 5)
    assert d["abs_heading_error_deg"] == pytest.approx((2.0 + 4.0) / 5)
    assert d["out_of_lane_share"] == pytest.approx(3 / 5)
    assert d["following_share"] == pytest.approx(3 / 5)
    assert d["headway_median"] == pytest.approx(1.0) and d["headway_below_1s_share"] == pytest.approx(1 / 3)
    assert d["speed_tracking_rmse"] == pytest.approx(2.0)
    assert d["ttc_below_3s_share"] == pytest.approx(1 / 5) and d["ttc_median"] == pytest.approx(3.5)
    assert d["lane_changes_per_episode"] == 1.0
    table = markdown_table({**result, "weights": PAPER_WEIGHTS})
    assert "time headway, median | 1.00 s" in table and "time out of lane | 60.0%" in table


def test_driving_scores_without_any_leader_are_absent_not_zero():
    a = EpisodeRecorder(1, {})
    a.add(1.0, _info(arrived=True), True, False)
    d = aggregate([a.finish()], PAPER_WEIGHTS, [a.samples])["driving"]
    assert d["headway_median"] is None and d["speed_tracking_rmse"] is None and d["following_share"] == 0.0
    assert "| time headway, median | - |" in markdown_table({**aggregate([a.record], PAPER_WEIGHTS, [a.samples]),
                                                            "weights": PAPER_WEIGHTS})  # fmt: skip


def test_confidence_interval():
    mean, half = mean_ci([1.0, 2.0, 3.0])
    assert mean == 2.0 and half == pytest.approx(4.303 * 1.0 / math.sqrt(3))
    assert mean_ci([5.0]) == (5.0, 0.0)
    assert t_critical(40) == 1.96 and t_critical(11) == t_critical(10)


def test_stabilisation_episode():
    import numpy as np

    from agents.curves import stabilisation_episode

    rising_then_flat = np.concatenate([np.linspace(-20, 10, 100), np.full(200, 10.0)])
    stable = stabilisation_episode(rising_then_flat, window=20)
    assert stable is not None and 90 <= stable <= 110
    jump_at_the_end = np.concatenate([np.zeros(280), np.full(20, 50.0)])
    assert stabilisation_episode(jump_at_the_end, window=20) is None  # not yet stable for a window
    assert stabilisation_episode(np.ones(10), window=10) is None  # too short to tell
