"""compare: the headline first, Table III exactly, the best per column, baselines and who beats whom; bad input."""

import json

import pytest

from agents import compare
from agents.ahp import PAPER_WEIGHTS
from sumo_env.errors import ConfigError


def _result(
    label, scores, successes, controller=None, privileged=False, total=0.9, collision=1.0, seed=0, events=None, family=None
):
    events = events or [0] * len(scores)
    records = [
        {"driving_score": s, "success": ok, "at_fault_collision": bool(e == 1), "right_of_way_violations": e // 2}
        for s, ok, e in zip(scores, successes, events, strict=True)
    ]
    return {
        "label": label,
        "controller": controller,
        "privileged": privileged,
        "backend": "sumo",
        "scenario": "roundabout",
        "seed": seed if family is None else family,
        "weights": PAPER_WEIGHTS,
        "total": total,
        "driving_score": sum(scores) / len(scores),
        "indicators": {"collision": collision, "lane_centering": 1.0, "efficiency": 0.5, "comfort": 0.9, "energy": 0.9},
        "collisions_at_fault": sum(e == 1 for e in events),
        "collisions_not_at_fault": 1,
        "right_of_way_violations": sum(e // 2 for e in events),
        "episode_records": records,
        "model": None if controller else f"runs/{label}-s{seed}",
        "train_seed": None if controller else seed,
    }


def _table(results):
    return compare.markdown(compare.table_from_results(results))


def test_headline_leads_table_iii_follows_and_the_maximum_is_bold():
    text = _table(
        [
            _result("ppo", [0.9] * 10, [True] * 10, total=0.95),
            _result("ppo", [0.8] * 10, [True] * 10, total=0.93, seed=1),
            _result("standstill", [0.0] * 10, [False] * 10, controller="standstill", total=0.857),
            _result("speed-limit", [0.99] * 10, [True] * 10, controller="speed-limit", privileged=True, total=0.99),
        ]
    )
    header = text.splitlines()[0]
    assert header.index("success") < header.index("driving score") < header.index("collision (eq. 13)")
    ppo = next(line for line in text.splitlines() if line.startswith("| ppo |"))
    assert "| ppo | 2 x 1 | 20 | 0.0 | **100.0%** | **0.8500 [" in ppo and "**0.9400 [0.9300, 0.9500]**" in ppo  # max: bold
    standstill = next(line for line in text.splitlines() if line.startswith("| standstill |"))
    assert "| 0.0000 |" in standstill and "0.8570" in standstill and "**0.8570" not in standstill  # the minimum: not bold
    privileged = next(line for line in text.splitlines() if line.startswith("| speed-limit *(privileged)* |"))
    assert "**" not in privileged.replace("*(privileged)*", "")  # never bolded, though highest
    assert "| ppo over ... | 0.000 [0.000, 0.000] | **1.000 [1.000, 1.000]** (beats) |" in text  # speed-limit ranks first


def test_results_scored_with_other_weights_are_not_averaged(tmp_path):
    a, b = _result("ppo", [0.5], [True]), _result("ppo", [0.5], [True], seed=1)
    b["weights"] = {**PAPER_WEIGHTS, "collision": 0.9}
    with pytest.raises(ConfigError, match="different Table III weights"):
        compare.table_from_results([a, b])


@pytest.mark.parametrize(
    "content, match",
    [
        ("[1, 2]", "not an eval.json written by evaluate"),
        ('{"label": "x"}', "missing backend"),
        ("not json", "not an eval.json"),
        (b"\x89PNG\r\n\x1a\n\x00\xff", "not an eval.json"),
    ],
)
def test_files_that_are_not_evaluations_are_one_line_errors(tmp_path, capsys, content, match):
    path = tmp_path / "eval.json"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    assert compare.main([str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert match in err and "\n" not in err


def test_a_real_round_trip_through_files(tmp_path):
    for i, result in enumerate(
        [_result("ppo", [0.7, 0.8], [True, True]), _result("lane-follower", [0.6, 0.6], [True, True], controller="lane-follower")]
    ):
        folder = tmp_path / f"r{i}"
        folder.mkdir()
        (folder / "eval.json").write_text(json.dumps(result))
    assert compare.main([str(tmp_path), "--out", str(tmp_path / "cmp")]) == 0
    saved = json.loads((tmp_path / "cmp" / "compare.json").read_text())
    assert saved["rows"]["ppo"]["improvement"]["lane-follower"][0] == 1.0
    assert (tmp_path / "cmp" / "compare.png").stat().st_size > 5000


def test_rows_are_ranked_safety_first_and_a_less_safe_row_never_beats():
    """A driver that scores higher but causes more safety events (a no-yield driver) ranks below and beats nobody."""
    honest = _result("map-limit", [0.85] * 100, [True] * 100, controller="map-limit")
    reckless = _result("fast", [0.95] * 96 + [0.0] * 4, [True] * 96 + [False] * 4, events=[0] * 96 + [1, 1, 2, 2])
    standstill = _result("standstill", [0.0] * 100, [False] * 100, controller="standstill")
    table = compare.table_from_results([standstill, reckless, honest])
    # safety first, though "fast" scores higher; a car that never moves crosses nothing and ranks last
    assert list(table["rows"]) == ["map-limit", "fast", "standstill"]
    fast = table["rows"]["fast"]
    assert fast["safety_rate"][0] == 40.0 and fast["improvement"]["map-limit"][1] > 0.5
    assert fast["beats"]["map-limit"] is False
    assert "(less safe)" in compare.markdown(table)
    assert fast["beats"] == {"map-limit": False, "standstill": True}  # a car that never crossed is no safety bar
    safe = _result("safe", [0.95] * 100, [True] * 100)
    assert compare.table_from_results([safe, honest])["rows"]["safe"]["beats"]["map-limit"] is True


def test_families_are_a_level_of_the_bootstrap_and_a_fresh_family_is_checked():
    """Five families of one baseline: the interval spans their spread, and the leave-one-out check is reported."""
    import numpy as np

    rng = np.random.default_rng(0)
    families = [
        _result(
            "lf", list(np.clip(rng.normal(0.8 + 0.02 * f, 0.05, 100), 0, 1)), [True] * 100, controller="lane-follower", family=f
        )
        for f in range(5)
    ]
    row = compare.table_from_results(families)["rows"]["lf"]
    assert (row["n"], row["families"], row["episodes"]) == (1, 5, 500)
    pooled = compare.stats.bootstrap_ci(
        [np.concatenate([np.array([e["driving_score"] for e in r["episode_records"]]) for r in families])]
    )
    assert row["driving_score"][2] - row["driving_score"][1] > pooled[2] - pooled[1]  # families widen it
    inside, total = row["families_inside"]
    assert total == 5 and 0 <= inside <= 5
    assert "fresh-family check" in compare.markdown(compare.table_from_results(families))


def test_an_eval_json_from_before_the_right_of_way_rules_is_refused(tmp_path):
    old = _result("ppo", [0.5], [True])
    del old["right_of_way_violations"]
    path = tmp_path / "eval.json"
    path.write_text(json.dumps(old))
    with pytest.raises(ConfigError, match="before the right-of-way rules"):
        compare.compare([path])


def test_no_row_beats_a_baseline_of_another_scenario():
    model = _result("ppo", [0.9] * 10, [True] * 10)
    model["scenario"] = "tiny"
    base = _result("lane-follower", [0.5] * 10, [True] * 10, controller="lane-follower")
    table = compare.table_from_results([model, base])
    assert table["rows"]["ppo (tiny, sumo)"]["improvement"] == {}
    assert "beats" not in compare.markdown(table)


def test_two_recipes_under_one_label_are_two_rows_and_seeds_of_one_recipe_one():
    """Two models both labelled "ppo" (the default label) but trained differently are never pooled as seeds."""
    seeds = []
    for seed in (0, 1):
        r = _result("ppo", [0.8] * 10, [True] * 10, seed=seed)
        r["recipe"] = "aaaa1111"
        seeds.append(r)
    other = _result("ppo", [0.6] * 10, [True] * 10, seed=0)
    other["recipe"], other["model"] = "bbbb2222", "runs/scratch-s0"
    rows = compare.table_from_results([*seeds, other])["rows"]
    assert set(rows) == {"ppo (recipe aaaa1111)", "ppo (recipe bbbb2222)"}
    assert rows["ppo (recipe aaaa1111)"]["n"] == 2 and rows["ppo (recipe bbbb2222)"]["n"] == 1
    assert list(compare.table_from_results(seeds)["rows"]) == ["ppo"]  # one recipe: the plain label


def test_validation_and_test_results_are_rows_of_their_own_and_never_compared():
    test = _result("ppo", [0.9] * 10, [True] * 10)
    validation = _result("ppo", [0.9] * 10, [True] * 10)
    validation["split"] = "validation"
    base = _result("lane-follower", [0.5] * 10, [True] * 10, controller="lane-follower")
    rows = compare.table_from_results([test, validation, base])["rows"]
    assert set(rows) == {"ppo (test split)", "ppo (validation split)", "lane-follower (test split)"}
    assert rows["ppo (validation split)"]["improvement"] == {}  # the baseline ran on the test split
    assert "lane-follower (test split)" in rows["ppo (test split)"]["improvement"]


def test_evaluate_records_the_recipe_and_refuses_a_model_of_another_algorithm(tmp_path, capsys):
    from helpers import train_run

    from agents import evaluate, runconfig

    run = train_run(tmp_path, "ppo", steps=128)
    config = runconfig.load(run).to_dict()
    same = {**config, "seed": 7, "versions": {}, "total_timesteps": 999}  # a seed and a target, not another recipe
    assert evaluate.recipe_id(config) == evaluate.recipe_id(same)
    assert evaluate.recipe_id(config) != evaluate.recipe_id({**config, "hyperparams": {**config["hyperparams"], "gamma": 0.9}})
    # an option added later, at the default that trains what its absence trained, leaves the id as it was
    before = {**config, "lagrangian": {"cost_limit": 0.01, "yield_gap": 3.0}}
    after = {**config, "lagrangian": {"cost_limit": 0.01, "yield_gap": 3.0, "multiplier_kp": 0.0, "pid_delay": 10}}
    assert evaluate.recipe_id(before) == evaluate.recipe_id(after)
    pid = {**after, "lagrangian": {**after["lagrangian"], "multiplier_kp": 30.0}}
    assert evaluate.recipe_id(before) != evaluate.recipe_id(pid)
    warm = {**config, "pretrain": {"anchor_steps": 20, "anchor_decay": 0.95}}
    assert evaluate.recipe_id(warm) == evaluate.recipe_id(
        {**warm, "pretrain": {**warm["pretrain"], "steering_anchor_decay": None}}
    )
    assert evaluate.recipe_id(warm) != evaluate.recipe_id(
        {**warm, "pretrain": {**warm["pretrain"], "steering_anchor_decay": 1.0}}
    )
    loose = tmp_path / "loose.zip"
    loose.write_bytes((run / "model.zip").read_bytes())  # a zip without its run config: --algo says what it is
    assert evaluate.main([str(loose), "--algo", "trpo", "--episodes", "1", "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert "holds a PPO model, not TRPO: say --algo ppo" in err and "\n" not in err


@pytest.mark.parametrize(
    "edit, match",
    [
        (lambda r: r.update(episode_records=[]), "no episode records"),
        (lambda r: r.update(episode_records="all"), "no episode records"),
        (lambda r: r["episode_records"][0].update(driving_score="high"), "driving_score is 'high'"),
        (lambda r: r["episode_records"][0].update(driving_score=7.0), "outside"),
        (lambda r: r["episode_records"][0].pop("success"), "success is None"),
        (lambda r: r["episode_records"].append(3), "episode record 2 is not a mapping"),
        (lambda r: r.update(label=None), "label is None"),
        (lambda r: r.update(collisions_at_fault=-1), "collisions_at_fault is -1"),
        (lambda r: r["indicators"].update(collision="x"), "an indicator is not a number"),
    ],
)
def test_edited_or_truncated_evaluations_are_one_line_not_tracebacks_or_nan_rows(tmp_path, capsys, edit, match):
    result = _result("ppo", [0.7, 0.8], [True, True])
    edit(result)
    path = tmp_path / "eval.json"
    path.write_text(json.dumps(result))
    assert compare.main([str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert match in err and "\n" not in err


def test_a_reference_row_is_compared_with_like_a_baseline(tmp_path, capsys):
    """A fine-tune against its warm start: --reference adds a model row to the probability-of-improvement columns."""
    honest = _result("map-limit", [0.85] * 100, [True] * 100, controller="map-limit")
    start = _result("clone", [0.80] * 100, [True] * 100)
    tuned = _result("fine-tune", [0.90] * 100, [True] * 100)
    table = compare.table_from_results([honest, start, tuned], references=["clone"])
    assert table["rows"]["fine-tune"]["beats"] == {"map-limit": True, "clone": True}
    assert "clone" not in table["rows"]["clone"]["improvement"]  # never against itself
    assert "clone" not in compare.table_from_results([honest, start, tuned])["rows"]["fine-tune"]["improvement"]
    with pytest.raises(ConfigError, match="--reference 'clone2' is no row of these results"):
        compare.table_from_results([honest, start, tuned], references=["clone2"])
    for name, r in (("a", start), ("b", tuned)):
        (tmp_path / name).mkdir()
        (tmp_path / name / "eval.json").write_text(json.dumps(r))
    assert compare.main([str(tmp_path / "a"), str(tmp_path / "b"), "--reference", "nope", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert "--reference 'nope'" in err and "\n" not in err and not (tmp_path / "o").exists()
