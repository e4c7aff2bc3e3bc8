import math

import pytest

from agents.ahp import PAPER_WEIGHTS
from agents.metrics import EpisodeRecorder, aggregate, collision_score, markdown_table


def _info(
    collided=False,
    arrived=False,
    lc=1.0,
    eff=0.5,
    comfort=1.0,
    energy=0.9,
    speed=5.0,
    ttc=math.inf,
    time=1.0,
    offset=0.0,
    heading=0.0,
    gap=None,
    leader_speed=None,
    progress=0.0,
    route_length=100.0,
    at_fault=None,
    off_road=False,
    speed_limit=10.0,
    right_of_way_violation=False,
    right_of_way_gap=math.inf,
):
    return {
        "rewards": {"lane_centering": lc, "efficient": eff, "comfort": comfort, "energy": energy},
        "collided": collided,
        "arrived": arrived,
        "speed": speed,
        "ttc": ttc,
        "time": time,
        "lane_offset": offset,
        "lane_width": 3.5,
        "heading_error": heading,
        "leader_gap": gap,
        "leader_speed": leader_speed,
        "progress": progress,
        "route_length": route_length,
        "off_road": off_road,
        "speed_limit": speed_limit,
        "collision_at_fault": (True if at_fault is None else at_fault) if collided else None,
        "right_of_way_violation": right_of_way_violation,
        "right_of_way_gap": right_of_way_gap,
    }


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
    # Table II weights by hand: collision 0, lane-centering 0.375, efficiency 0.35, comfort 1.0, energy 0.9
    assert result["total"] == pytest.approx(0.4764 * 0.0 + 0.2853 * 0.375 + 0.1428 * 0.35 + 0.0634 * 1.0 + 0.0320 * 0.9)
    table = markdown_table({**result, "weights": PAPER_WEIGHTS}, "t")
    assert table.index("success rate") < table.index("driving score") < table.index("collision score (eq. 13)")


def test_behaviour_scores_from_hand_made_steps():
    a = EpisodeRecorder(1, {})
    steps = [
        _info(offset=0.2, heading=math.radians(2.0), gap=10.0, speed=10.0, leader_speed=8.0, ttc=5.0),
        _info(offset=0.2, heading=0.0, gap=40.0, speed=10.0, leader_speed=30.0),  # following, but not closely: no tracking
        _info(offset=1.0, heading=math.radians(-4.0), gap=5.0, speed=10.0, leader_speed=12.0, ttc=2.0),  # out of lane (> 0.85)
        _info(offset=-1.6, heading=0.0, gap=80.0, speed=10.0, leader_speed=10.0),  # crossed into the next lane; leader too far
        _info(offset=-1.5, heading=0.0, speed=0.5, gap=3.0, leader_speed=0.0, arrived=True),  # standing: not following
    ]
    steps[1]["right_of_way_gap"], steps[2]["right_of_way_gap"] = 2.5, 6.5  # two give-way entries, a car coming
    for k, info in enumerate(steps):
        a.add(1.0, info, k == len(steps) - 1, False)
    samples = [a.samples]
    result = aggregate([a.finish()], PAPER_WEIGHTS, samples)
    d = result["behaviour"]
    assert d["abs_lane_offset"] == pytest.approx((0.2 + 0.2 + 1.0 + 1.6 + 1.5) / 5)
    assert d["abs_heading_error_deg"] == pytest.approx((2.0 + 4.0) / 5)
    assert d["out_of_lane_share"] == pytest.approx(3 / 5)
    assert d["following_share"] == pytest.approx(3 / 5)
    assert d["headway_median"] == pytest.approx(1.0) and d["headway_below_1s_share"] == pytest.approx(1 / 3)
    assert d["speed_tracking_rmse"] == pytest.approx(2.0)
    assert d["ttc_below_3s_share"] == pytest.approx(1 / 5) and d["ttc_median"] == pytest.approx(3.5)
    assert d["lane_changes_per_episode"] == 1.0
    assert d["entry_gap_median"] == pytest.approx(4.5) and d["entry_gaps_under_3s_share"] == pytest.approx(0.5)
    assert d["samples"]["entry_gap"] == [2.5, 6.5]
    table = markdown_table({**result, "weights": PAPER_WEIGHTS})
    assert "time headway, median | 1.00 s" in table and "time out of lane | 60.0%" in table


def test_behaviour_scores_without_any_leader_are_absent_not_zero():
    a = EpisodeRecorder(1, {})
    a.add(1.0, _info(arrived=True), True, False)
    d = aggregate([a.finish()], PAPER_WEIGHTS, [a.samples])["behaviour"]
    assert d["headway_median"] is None and d["speed_tracking_rmse"] is None and d["following_share"] == 0.0
    assert "| time headway, median | - |" in markdown_table(
        {**aggregate([a.record], PAPER_WEIGHTS, [a.samples]), "weights": PAPER_WEIGHTS}
    )


def _episode(steps, seed=0):
    recorder = EpisodeRecorder(seed, {"entry": "in0", "exit": "out1"})
    for k, info in enumerate(steps):
        recorder.add(0.0, info, k == len(steps) - 1, False)
    return recorder.finish()


def test_driving_score_of_an_arrived_episode_by_hand():
    # two steps: efficiency 0.6 and 0.8, comfort 1.0, energy 0.9, lane-centering 1.0, TTC 1.0 s then inf
    e = _episode([_info(eff=0.6, ttc=1.0, progress=50.0), _info(eff=0.8, arrived=True, progress=100.0)])
    assert e.route_completion == 1.0 and e.ttc_within_bound == 0.5
    assert e.driving_score == pytest.approx((5 * 0.7 + 5 * 0.5 + 2 * 1.0 + 1 * 0.9 + 1 * 1.0) / 14)


def test_a_time_out_completes_part_of_the_route():
    e = _episode([_info(eff=0.5, progress=30.0), _info(eff=0.5, progress=60.0)])  # truncated at 60 of 100 m
    assert e.route_completion == pytest.approx(0.6) and not e.success
    assert e.driving_score == pytest.approx(0.6 * (5 * 0.5 + 5 * 1.0 + 2 * 1.0 + 0.9 + 1.0) / 14)


def test_standing_still_rolling_a_little_an_at_fault_collision_or_leaving_the_road_score_zero():
    assert _episode([_info(progress=0.0)] * 3).driving_score == 0.0
    assert _episode([_info(progress=2.0)] * 3).driving_score == 0.0  # 2% of the route: not making progress
    assert _episode([_info(progress=80.0), _info(progress=90.0, collided=True, at_fault=True)]).driving_score == 0.0
    assert _episode([_info(progress=80.0), _info(progress=90.0, off_road=True)]).driving_score == 0.0


def test_a_collision_the_ego_did_not_cause_keeps_partial_credit_times_the_collision_penalty():
    e = _episode([_info(progress=40.0), _info(progress=50.0, collided=True, at_fault=False)])
    assert not e.at_fault_collision and e.not_at_fault_collision and not e.success
    assert e.driving_score == pytest.approx(0.60 * 0.5 * (5 * 0.5 + 5 * 1.0 + 2 * 1.0 + 0.9 + 1.0) / 14)


def test_a_right_of_way_violation_zeroes_the_episode_and_counts_as_a_safety_event():
    clean = _episode([_info(progress=50.0), _info(progress=100.0, arrived=True)])
    once = _episode([_info(progress=50.0, right_of_way_violation=True), _info(progress=100.0, arrived=True)])
    twice = _episode(
        [_info(progress=50.0, right_of_way_violation=True), _info(progress=100.0, arrived=True, right_of_way_violation=True)]
    )
    assert once.success and once.right_of_way_violations == 1 and twice.right_of_way_violations == 2
    assert clean.driving_score > 0.5 and once.driving_score == 0.0 and twice.driving_score == 0.0
    result = aggregate([clean, once, twice], PAPER_WEIGHTS)
    assert result["right_of_way_violations"] == 3 and result["safety_events_per_1000"] == pytest.approx(1000.0)


def test_an_episode_that_arrives_after_a_collision_is_no_success():
    e = _episode([_info(collided=True, at_fault=False, progress=90.0), _info(arrived=True, progress=100.0)])
    assert e.collided and e.arrived and not e.success
    result = aggregate([e], PAPER_WEIGHTS)
    assert result["success_rate"] == 0.0 and result["collisions_not_at_fault"] == 1


def test_collision_rates_per_hour_and_per_1000_km():
    # 2 episodes of 1800 s each (1 h in all) and 5 km each (10 km): one collision
    a = _episode([_info(time=1800.0, progress=5000.0, route_length=5000.0, arrived=True)])
    b = _episode([_info(time=1800.0, progress=5000.0, route_length=6000.0, collided=True)])
    result = aggregate([a, b], PAPER_WEIGHTS)
    assert result["collisions_per_hour"] == pytest.approx(1.0) and result["collisions_per_1000_km"] == pytest.approx(100.0)


def test_efficiency_against_the_arm_limit_and_travel_speed():
    # speeds 8 and 12 m/s on lanes limited to 8 and 13.89: mean speed 10 of the arm's 13.89
    e = _episode(
        [
            _info(speed=8.0, speed_limit=8.0, time=5.0),
            _info(speed=12.0, speed_limit=13.89, time=10.0, arrived=True, progress=100.0),
        ]
    )
    result = aggregate([e], PAPER_WEIGHTS)
    assert result["efficiency_arm_limit"] == pytest.approx(10.0 / 13.89)
    assert result["mean_travel_speed"] == pytest.approx(100.0 / 10.0) and result["travel_times"] == {"in0->out1": 10.0}


def test_stabilisation_episode():
    import numpy as np

    from agents.curves import stabilisation_episode

    rising_then_flat = np.concatenate([np.linspace(-20, 10, 100), np.full(200, 10.0)])
    stable = stabilisation_episode(rising_then_flat, window=20)
    assert stable is not None and 90 <= stable <= 110
    jump_at_the_end = np.concatenate([np.zeros(280), np.full(20, 50.0)])
    assert stabilisation_episode(jump_at_the_end, window=20) is None  # not yet stable for a window
    assert stabilisation_episode(np.ones(10), window=10) is None  # too short to tell


def test_learning_curves_of_several_runs_and_bad_input(tmp_path, capsys):
    from tools import learning_curves

    for name, success in (("a", "True"), ("b", "False")):
        run = tmp_path / name
        run.mkdir()
        rows = "".join(f"{1.0 + k},{50 + k},{k * 0.1},{success}\n" for k in range(30))
        (run / "monitor.csv").write_text('#{"t_start": 0}\nr,l,t,is_success\n' + rows)
    out = tmp_path / "curves.png"
    assert learning_curves.main([f"A={tmp_path / 'a'}", f"B={tmp_path / 'b'}", "--window", "5", "--out", str(out)]) == 0
    assert out.stat().st_size > 5000
    assert learning_curves.main([str(tmp_path / "a"), "--out", str(out)]) == 2
    assert learning_curves.main([f"C={tmp_path}", "--out", str(tmp_path / "c.png")]) == 2
    assert "no monitor.csv" in capsys.readouterr().err and not (tmp_path / "c.png").exists()


def test_learning_curves_draw_the_constraint_of_lagrangian_runs(tmp_path):
    """A run with a multiplier history gets the cost and multiplier panels; the cost is the episode-weighted mean
    over the last COST_WINDOW multiplier steps; a broken history is one line, not a figure."""
    import json

    import numpy as np

    from tools import learning_curves

    rows = [{"steps": 2048 * (k + 1), "episodes": 2 * (k % 2), "episode_cost": 0.5, "multiplier": 0.5 + k} for k in range(4)]
    cost = learning_curves.windowed_cost(rows, window=2)
    assert np.isnan(cost[0]) and cost[1:].tolist() == [0.5, 0.5, 0.5]  # a step without an episode adds nothing
    rows[3]["episode_cost"] = 0.0
    assert learning_curves.windowed_cost(rows, window=2)[3] == 0.0  # steps 2 (no episode) and 3
    assert learning_curves.windowed_cost(rows, window=4)[3] == pytest.approx(0.25)  # steps 1 and 3, 2 episodes each

    run = tmp_path / "lag"
    run.mkdir()
    lines = "".join(f"{1.0 + k},{50 + k},{k * 0.1},True\n" for k in range(30))
    (run / "monitor.csv").write_text('#{"t_start": 0}\nr,l,t,is_success\n' + lines)
    (run / "lagrangian.json").write_text(json.dumps({"multiplier": 3.5, "history": rows}))
    (run / "config.yaml").write_text("lagrangian:\n  cost_limit: 0.01\n")
    assert learning_curves.cost_limit(run) == 0.01 and learning_curves.cost_limit(tmp_path) is None
    plain, both = tmp_path / "plain.png", tmp_path / "both.png"
    (tmp_path / "plain").mkdir()
    (tmp_path / "plain" / "monitor.csv").write_text((run / "monitor.csv").read_text())
    assert learning_curves.main([f"A={tmp_path / 'plain'}", "--out", str(plain)]) == 0
    assert learning_curves.main([f"A={tmp_path / 'plain'}", f"L={run}", "--out", str(both)]) == 0
    from PIL import Image

    assert Image.open(both).size[1] > 1.5 * Image.open(plain).size[1]  # two rows of panels, not one
    from agents.lagrangian import history

    assert "success_multiplier" not in history(run)[0]
    floor = [{**r, "success_rate": 0.8, "success_multiplier": 0.1 * k} for k, r in enumerate(rows)]
    (run / "lagrangian.json").write_text(json.dumps({"multiplier": 3.5, "history": floor}))
    assert [r["success_multiplier"] for r in history(run)] == pytest.approx([0.0, 0.1, 0.2, 0.3])
    assert learning_curves.main([f"L={run}", "--out", str(tmp_path / "floor.png")]) == 0
    (run / "lagrangian.json").write_text('{"history": [{"steps": 1}]}')
    assert learning_curves.main([f"L={run}", "--out", str(tmp_path / "broken.png")]) == 2
    assert not (tmp_path / "broken.png").exists()


def test_driving_score_bounds_progress_threshold_and_completion_clamp():
    from agents import scores

    perfect = dict.fromkeys(scores.WEIGHTS, 1.0)
    assert scores.driving_score(scores.MIN_PROGRESS, False, False, perfect) == pytest.approx(scores.MIN_PROGRESS)
    assert scores.driving_score(scores.MIN_PROGRESS - 1e-9, False, False, perfect) == 0.0
    assert scores.driving_score(1.5, False, False, perfect) == 1.0  # completion over 1 (a rounding past the exit) is 1
    assert scores.driving_score(1.0, True, False, perfect) == 0.0 and scores.driving_score(1.0, False, True, perfect) == 0.0


def test_step_quality_weighs_each_term_and_bounds_ttc_and_lane_centering():
    from agents import scores

    rewards = {"efficient": 0.6, "comfort": 0.5, "energy": 0.25, "lane_centering": -0.4}
    total = sum(scores.WEIGHTS.values())
    at_bound = scores.step_quality(rewards, scores.TTC_BOUND)
    assert at_bound == pytest.approx((5 * 0.6 + 5 * 1.0 + 2 * 0.5 + 1 * 0.25 + 1 * 0.0) / total)
    below = scores.step_quality(rewards, scores.TTC_BOUND - 1e-6)
    assert below == pytest.approx((5 * 0.6 + 2 * 0.5 + 0.25) / total)
    assert scores.step_quality({**rewards, "lane_centering": 0.8}, 10.0) == pytest.approx(at_bound + 0.8 / total)


def test_route_completion_is_the_share_driven_clamped_to_0_1_and_0_for_no_route():
    from agents import scores

    assert scores.route_completion(50.0, 200.0) == 0.25
    assert scores.route_completion(250.0, 200.0) == 1.0  # a rounding past the exit counts as the whole route
    assert scores.route_completion(-3.0, 200.0) == 0.0
    assert scores.route_completion(0.3, 0.5) == pytest.approx(0.6)  # a route under a metre is still a route
    assert scores.route_completion(5.0, 0.0) == 0.0 and scores.route_completion(0.0, 0.0) == 0.0  # no route: nothing done
    assert scores.route_completion(5.0, -1.0) == 0.0


def test_the_infraction_penalty_multiplies_per_infraction_and_is_1_without_any():
    from agents import scores

    assert scores.infraction_penalty() == 1.0
    assert scores.infraction_penalty(1) == pytest.approx(0.60) and scores.infraction_penalty(2) == pytest.approx(0.36)
    assert scores.infraction_penalty(right_of_way_violations=1) == 0.0
    perfect = dict.fromkeys(scores.WEIGHTS, 1.0)
    assert scores.driving_score(1.0, False, False, perfect) == 1.0  # the default: no infraction
