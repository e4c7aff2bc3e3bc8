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
    assert "| ppo | 2 |" in text and "±" in text and "| lane-follower | 1 |" in text and "**" in text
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
