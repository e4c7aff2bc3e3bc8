"""evaluate and compare: the paper's methodology on test seeds, tables, the chart, bad input."""

import json

import pytest
from helpers import train_run

from agents import compare, evaluate
from sumo_env.errors import ConfigError


def test_compare_table_and_chart(tmp_path):
    runs = [train_run(tmp_path / f"s{s}", "ppo", "--seed", str(s)) for s in (0, 1)]
    for run in runs:
        assert evaluate.main([str(run), "--episodes", "2", "--no-progress"]) == 0
    base = tmp_path / "lf"
    assert evaluate.main(["--controller", "lane-follower", "--scenario", "tiny", "--episodes", "2", "--out", str(base),
                          "--no-progress"]) == 0  # fmt: skip
    out = tmp_path / "cmp"
    assert compare.main([*(str(r / "eval") for r in runs), str(base / "eval.json"), "--out", str(out)]) == 0
    text = (out / "compare.md").read_text()
    assert "| ppo | 2 | 4 |" in text and "| lane-follower | 1 | 2 |" in text and "| ppo over ... |" in text
    assert (out / "compare.png").stat().st_size > 5000


def test_model_from_another_observation_space_is_refused(tmp_path):
    config = tmp_path / "small.yml"
    config.write_text("env: {neighbours: 2}\n")
    run = train_run(tmp_path, "ppo", "--config", str(config))
    lone = tmp_path / "lone"
    lone.mkdir()
    (run / "model.zip").rename(lone / "model.zip")  # no config.yaml beside it: the env takes its defaults
    with pytest.raises(ConfigError, match=r"trained on observation space .*\(3, 7\).*\(9, 7\)"):
        evaluate.evaluate(evaluate.build_parser().parse_args([str(lone / "model.zip"), "--algo", "ppo", "--scenario", "tiny"]))
    assert evaluate.main([str(lone / "model.zip"), "--algo", "ppo", "--scenario", "tiny"]) == 2


def test_validation_split_uses_its_own_seeds(tmp_path):
    out = tmp_path / "v"
    assert evaluate.main(["--controller", "lane-follower", "--scenario", "tiny", "--episodes", "2", "--split", "validation",
                          "--seed", "3", "--out", str(out), "--no-progress", "--plots", "0"]) == 0  # fmt: skip
    result = json.loads((out / "eval.json").read_text())
    assert [r["seed"] for r in result["episode_records"]] == [1_010_300_000, 1_010_300_001]
    assert result["split"] == "validation"


def test_cli_errors_are_one_line(tmp_path, capsys):
    assert evaluate.main([str(tmp_path / "missing")]) == 2
    assert "no model at" in capsys.readouterr().err
    assert evaluate.main(["--controller", "lane-follower", "--seed", "-10", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("evaluate: error: --seed (the test family) must be an integer in [0, 10,000)") and "\n" not in err


@pytest.mark.parametrize("backend, scenario", [("sumo", "tiny"), ("highway", "roundabout")])
def test_standstill_scores_zero_on_the_driving_score_on_both_backends(tmp_path, backend, scenario):
    out = tmp_path / backend
    assert evaluate.main(["--controller", "standstill", "--backend", backend, "--scenario", scenario, "--episodes", "2",
                          "--out", str(out), "--no-progress", "--plots", "0"]) == 0  # fmt: skip
    result = json.loads((out / "eval.json").read_text())
    assert result["success_rate"] == 0.0 and result["driving_score"] == 0.0 and result["collisions"] == 0
    assert result["total"] > 0.85  # while the paper's Table III total rates it highly


def test_baselines_in_one_table_on_the_same_seeds(tmp_path, capsys):
    out = tmp_path / "baselines"
    assert evaluate.main(["--baselines", "--scenario", "tiny", "--episodes", "2", "--out", str(out), "--no-progress",
                          "--plots", "0"]) == 0  # fmt: skip
    text = capsys.readouterr().out
    for name in ("standstill", "lane-follower", "lane-follower-tuned", "speed-limit", "sumo-driver"):
        result = json.loads((out / name / "eval.json").read_text())
        assert [r["seed"] for r in result["episode_records"]] == [1_000_000, 1_000_001]
    assert "| speed-limit *(privileged)* |" in text and "| sumo-driver *(privileged)* |" in text
    assert "| standstill | 1 | 2 | 0.0% | 0.0000 |" in text


def test_robustness_against_demand_on_the_same_seeds(tmp_path):
    out = tmp_path / "robust"
    assert evaluate.main(["--controller", "lane-follower", "--scenario", "tiny", "--episodes", "1", "--demand", "0,1.5",
                          "--out", str(out), "--no-progress", "--plots", "0"]) == 0  # fmt: skip
    low = json.loads((out / "demand-0" / "eval.json").read_text())
    high = json.loads((out / "demand-1.5" / "eval.json").read_text())
    assert low["demand_scale"] == 0.0 and high["demand_scale"] == 1.5
    assert low["episode_records"][0]["seed"] == high["episode_records"][0]["seed"]
    assert (out / "robustness.png").stat().st_size > 5000
    assert evaluate.main(["--controller", "lane-follower", "--demand", "fast", "--out", str(out)]) == 2
