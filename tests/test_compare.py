"""compare: the headline first, Table III exactly, the best per column, baselines and who beats whom; bad input."""

import json

import pytest

from agents import compare
from agents.ahp import PAPER_WEIGHTS
from sumo_env.errors import ConfigError


def _result(label, scores, successes, controller=None, privileged=False, total=0.9, collision=1.0, seed=0):
    records = [{"driving_score": s, "success": ok} for s, ok in zip(scores, successes, strict=True)]
    return {
        "label": label, "controller": controller, "privileged": privileged, "backend": "sumo", "scenario": "roundabout",
        "seed": seed, "weights": PAPER_WEIGHTS, "total": total, "driving_score": sum(scores) / len(scores),
        "indicators": {"collision": collision, "lane_centering": 1.0, "efficiency": 0.5, "comfort": 0.9, "energy": 0.9},
        "collisions_at_fault": 0, "collisions_not_at_fault": 1, "episode_records": records,
    }  # fmt: skip


def _table(results):
    return compare.markdown(compare.table_from_results(results))


def test_headline_leads_table_iii_follows_and_the_maximum_is_bold():
    text = _table([
        _result("ppo", [0.9] * 10, [True] * 10, total=0.95),
        _result("ppo", [0.8] * 10, [True] * 10, total=0.93, seed=1),
        _result("standstill", [0.0] * 10, [False] * 10, controller="standstill", total=0.857),
        _result("speed-limit", [0.99] * 10, [True] * 10, controller="speed-limit", privileged=True, total=0.99),
    ])  # fmt: skip
    header = text.splitlines()[0]
    assert header.index("success") < header.index("driving score") < header.index("collision (eq. 13)")
    ppo = next(line for line in text.splitlines() if line.startswith("| ppo |"))
    assert "| ppo | 2 | 20 | **100.0%** | **0.8500 [" in ppo and "**0.9400 [0.9300, 0.9500]**" in ppo  # total: max, bold
    standstill = next(line for line in text.splitlines() if line.startswith("| standstill |"))
    assert "| 0.0000 |" in standstill and "0.8570" in standstill and "**0.8570" not in standstill  # the minimum: not bold
    privileged = next(line for line in text.splitlines() if line.startswith("| speed-limit *(privileged)* |"))
    assert "**" not in privileged.replace("*(privileged)*", "")  # never bolded, though highest
    assert "| ppo over ... | **1.000 [1.000, 1.000]** (beats) | 0.000 [0.000, 0.000] |" in text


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
    for i, result in enumerate([_result("ppo", [0.7, 0.8], [True, True]), _result("lane-follower", [0.6, 0.6], [True, True],
                                                                                   controller="lane-follower")]):  # fmt: skip
        folder = tmp_path / f"r{i}"
        folder.mkdir()
        (folder / "eval.json").write_text(json.dumps(result))
    assert compare.main([str(tmp_path), "--out", str(tmp_path / "cmp")]) == 0
    saved = json.loads((tmp_path / "cmp" / "compare.json").read_text())
    assert saved["rows"]["ppo"]["improvement"]["lane-follower"][0] == 1.0
    assert (tmp_path / "cmp" / "compare.png").stat().st_size > 5000
