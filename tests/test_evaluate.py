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
    assert (
        evaluate.main(
            ["--controller", "lane-follower", "--scenario", "tiny", "--episodes", "2", "--out", str(base), "--no-progress"]
        )
        == 0
    )
    out = tmp_path / "cmp"
    assert compare.main([*(str(r / "eval") for r in runs), str(base / "eval.json"), "--out", str(out)]) == 0
    text = (out / "compare.md").read_text()
    assert "| ppo | 2 x 1 | 4 |" in text and "| lane-follower | 1 x 1 | 2 |" in text and "| ppo over ... |" in text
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
    assert (
        evaluate.main(
            [
                "--controller",
                "lane-follower",
                "--scenario",
                "tiny",
                "--episodes",
                "2",
                "--split",
                "validation",
                "--seed",
                "3",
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
    assert (
        evaluate.main(
            [
                "--controller",
                "standstill",
                "--backend",
                backend,
                "--scenario",
                scenario,
                "--episodes",
                "2",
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
    assert result["success_rate"] == 0.0 and result["driving_score"] == 0.0 and result["collisions"] == 0
    assert result["total"] > 0.85  # while the paper's Table III total rates it highly


def test_baselines_in_one_table_on_the_same_seeds(tmp_path, capsys):
    out = tmp_path / "baselines"
    assert (
        evaluate.main(
            ["--baselines", "--scenario", "tiny", "--episodes", "2", "--out", str(out), "--no-progress", "--plots", "0"]
        )
        == 0
    )
    text = capsys.readouterr().out
    for name in (
        "standstill",
        "lane-follower",
        "lane-follower-tuned",
        "map-limit",
        "no-yield",
        "late-yield",
        "speed-limit",
        "sumo-driver",
    ):
        result = json.loads((out / name / "eval.json").read_text())
        assert [r["seed"] for r in result["episode_records"]] == [1_000_000, 1_000_001]
    assert "| speed-limit *(privileged)* |" in text and "| sumo-driver *(privileged)* |" in text
    assert "| standstill | 1 x 1 | 2 | no crossing | 0.0% | 0.0000 |" in text  # a car that never moves crosses nothing


def test_robustness_against_demand_on_the_same_seeds(tmp_path):
    out = tmp_path / "robust"
    assert (
        evaluate.main(
            [
                "--controller",
                "lane-follower",
                "--scenario",
                "tiny",
                "--episodes",
                "1",
                "--demand",
                "0,1.5",
                "--out",
                str(out),
                "--no-progress",
                "--plots",
                "0",
            ]
        )
        == 0
    )
    low = json.loads((out / "demand-0" / "eval.json").read_text())
    high = json.loads((out / "demand-1.5" / "eval.json").read_text())
    assert low["demand_scale"] == 0.0 and high["demand_scale"] == 1.5
    assert low["episode_records"][0]["seed"] == high["episode_records"][0]["seed"]
    assert (out / "robustness.png").stat().st_size > 5000
    assert evaluate.main(["--controller", "lane-follower", "--demand", "fast", "--out", str(out)]) == 2


def test_families_evaluates_the_run_family_and_the_next_ones(tmp_path):
    out = tmp_path / "fam"
    assert (
        evaluate.main(
            [
                "--controller",
                "lane-follower",
                "--scenario",
                "tiny",
                "--episodes",
                "1",
                "--families",
                "3",
                "--seed",
                "7",
                "--out",
                str(out),
                "--no-progress",
                "--plots",
                "0",
            ]
        )
        == 0
    )
    seeds = [json.loads((out / f"s{f}" / "eval.json").read_text())["episode_records"][0]["seed"] for f in (7, 8, 9)]
    assert seeds == [1_700_000, 1_800_000, 1_900_000]


POLICY = """
import numpy as np

class Careful:
    \"\"\"Creeps forward at a fifth of the throttle (a user's own driver).\"\"\"

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return np.array([0.2, 0.0], dtype=np.float32), state

careful = Careful()

def make(env):
    assert env.observation_space.shape[0] == 9
    return Careful()

not_a_driver = 42

class Wrong:
    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return np.zeros(3), None
"""


def test_a_users_own_policy_is_evaluated_like_any_row(tmp_path, monkeypatch):
    (tmp_path / "my_drivers.py").write_text(POLICY)
    monkeypatch.syspath_prepend(str(tmp_path))
    for spec, label in (
        ("my_drivers:careful", "careful"),
        ("my_drivers:make", "make"),
        (f"{tmp_path / 'my_drivers.py'}:Careful", "Careful"),
    ):
        out = tmp_path / label
        assert (
            evaluate.main(
                ["--policy", spec, "--scenario", "tiny", "--episodes", "1", "--out", str(out), "--no-progress", "--plots", "0"]
            )
            == 0
        )
        result = json.loads((out / "eval.json").read_text())
        assert result["label"] == label and result["policy"] == spec and result["privileged"] is False
        assert result["episode_records"][0]["seed"] == 1_000_000


@pytest.mark.parametrize(
    "spec, match",
    [
        ("nocolon", "takes MODULE:ATTRIBUTE"),
        ("no_such_module_xyz:f", "cannot import 'no_such_module_xyz'"),
        ("my_drivers:missing", "has no attribute 'missing'"),
        ("my_drivers:not_a_driver", "has no predict"),
        ("my_drivers:Wrong", "shape (3,)"),
    ],
)
def test_a_bad_policy_is_a_one_line_error(tmp_path, monkeypatch, capsys, spec, match):
    (tmp_path / "my_drivers.py").write_text(POLICY)
    monkeypatch.syspath_prepend(str(tmp_path))
    assert (
        evaluate.main(
            [
                "--policy",
                spec,
                "--scenario",
                "tiny",
                "--episodes",
                "1",
                "--out",
                str(tmp_path / "o"),
                "--no-progress",
                "--plots",
                "0",
            ]
        )
        == 2
    )
    err = capsys.readouterr().err.strip()
    assert match in err and "\n" not in err and err.startswith("evaluate: error:")


@pytest.mark.parametrize("families", ["0", "-2", "101"])
def test_families_out_of_range_is_a_one_line_error(tmp_path, capsys, families):
    assert evaluate.main(["--controller", "lane-follower", "--families", families, "--out", str(tmp_path / "x")]) == 2
    assert "--families must be in [1, 100]" in capsys.readouterr().err


def test_a_model_trained_with_sumo_protecting_the_ego_is_refused_unless_privileged(tmp_path, capsys):
    config = tmp_path / "safe.yml"
    config.write_text("env: {sumo_safety: true}\n")
    from agents import train

    assert (
        train.main(
            [
                "--scenario",
                "tiny",
                "--total-timesteps",
                "128",
                "--config",
                str(config),
                "--out",
                str(tmp_path / "refused"),
                "--no-progress",
            ]
        )
        == 2
    )
    assert "train it with --privileged" in capsys.readouterr().err
    run = train_run(tmp_path, "ppo", "--config", str(config), "--privileged")
    assert evaluate.main([str(run), "--episodes", "1", "--no-progress", "--plots", "0"]) == 2
    err = capsys.readouterr().err
    assert "sets sumo_safety=True" in err and "--privileged" in err
    out = tmp_path / "priv"
    assert evaluate.main([str(run), "--episodes", "1", "--no-progress", "--plots", "0", "--privileged", "--out", str(out)]) == 0
    result = json.loads((out / "eval.json").read_text())
    assert result["privileged"] is True and result["privileged_options"] == ["sumo_safety"]
    assert "privileged: sumo_safety" in result["label"]


def test_a_models_robustness_plot_goes_beside_its_own_results_not_into_a_shared_folder(tmp_path, monkeypatch):
    from helpers import train_run

    run = train_run(tmp_path, "ppo", steps=128)
    monkeypatch.chdir(tmp_path)  # where a shared runs/robustness would have been written
    assert evaluate.main([str(run), "--episodes", "1", "--demand", "0,1", "--no-progress"]) == 0
    assert (run / "eval" / "tiny-sumo" / "robustness.png").is_file()
    assert not (tmp_path / "runs" / "robustness").exists()


def test_an_out_that_cannot_be_a_folder_is_refused_before_any_episode(tmp_path, capsys):
    blocker = tmp_path / "afile"
    blocker.write_text("mine\n")
    for out in (blocker, blocker / "sub"):
        assert (
            evaluate.main(
                ["--controller", "lane-follower", "--scenario", "tiny", "--episodes", "1", "--out", str(out), "--no-progress"]
            )
            == 2
        )
        err = capsys.readouterr().err.strip()
        assert "is a file, not a folder" in err and "\n" not in err
    assert blocker.read_text() == "mine\n"
