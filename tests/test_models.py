"""The shipped models (models/): each folder is complete and small, and the best SUMO model still drives.

The slow test re-evaluates it on 10 test episodes: an env change that breaks trained policies (an observation
feature moved, a unit changed, a controller retuned) fails it.
"""

import json
from pathlib import Path

import pytest

from agents import evaluate

MODELS = Path(__file__).resolve().parent.parent / "models"
SHIPPED = sorted(p for p in MODELS.iterdir() if p.is_dir()) if MODELS.is_dir() else []


def test_models_are_shipped():
    assert "roundabout-sumo-ppo" in [p.name for p in SHIPPED]


@pytest.mark.parametrize("folder", SHIPPED, ids=[p.name for p in SHIPPED])
def test_a_model_folder_holds_the_model_its_config_and_its_report(folder):
    assert {"model.zip", "config.yaml", "report.md", "report.json"} <= {p.name for p in folder.iterdir()}
    report = json.loads((folder / "report.json").read_text())
    name = folder.name.removesuffix("-scratch")
    scenario, backend, algo = name.rsplit("-", 2)
    assert (report["scenario"], report["backend"], report["algo"]) == (scenario, backend, algo)
    assert "right_of_way_violations" in report  # measured under the current rules (tools.ship_model --refresh)
    assert report["split"] == "test" and report["episodes"] >= 100
    assert (folder / "model.zip").stat().st_size < 1_000_000


def test_the_models_are_small():
    shipped = [folder / name for folder in SHIPPED for name in ("model.zip", "config.yaml", "report.md", "report.json")]
    assert sum(p.stat().st_size for p in shipped) < 5_000_000  # not eval/ folders a user's evaluate wrote there


@pytest.mark.slow
def test_the_best_sumo_model_still_drives_the_roundabout(tmp_path):
    out = tmp_path / "eval"
    assert (
        evaluate.main(
            [str(MODELS / "roundabout-sumo-ppo"), "--episodes", "10", "--no-progress", "--plots", "0", "--out", str(out)]
        )
        == 0
    )
    result = json.loads((out / "eval.json").read_text())
    assert result["success_rate"] >= 0.9 and result["collisions_at_fault"] <= 1


@pytest.mark.slow
def test_the_from_scratch_model_reproduces_its_report(tmp_path):
    """evaluate models/roundabout-sumo-ppo-scratch on its report's episodes gives the report's figures (seeded SUMO,
    deterministic actions: the same episodes, not just similar ones)."""
    folder = MODELS / "roundabout-sumo-ppo-scratch"
    report = json.loads((folder / "report.json").read_text())
    out = tmp_path / "eval"
    args = [str(folder), "--episodes", str(report["episodes"]), "--seed", str(report["seed"]), "--no-progress"]
    assert evaluate.main([*args, "--plots", "0", "--out", str(out)]) == 0
    result = json.loads((out / "eval.json").read_text())
    for key in ("success_rate", "collisions_at_fault", "collisions_not_at_fault", "right_of_way_violations", "total_steps"):
        assert result[key] == report[key], key
    assert result["driving_score"] == pytest.approx(report["driving_score"], abs=1e-9)


def test_ship_model_refuses_what_is_not_a_run_and_never_replaces_a_folder(tmp_path, capsys):
    from tools import ship_model

    assert ship_model.main([str(tmp_path), "--models", str(tmp_path / "models")]) == 2
    assert "not a run folder" in capsys.readouterr().err
    models = tmp_path / "models"
    (models / "roundabout-sumo-ppo").mkdir(parents=True)
    assert ship_model.main([str(MODELS / "roundabout-sumo-ppo"), "--models", str(models)]) == 2
    assert "exists" in capsys.readouterr().err and not any((models / "roundabout-sumo-ppo").iterdir())
    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "model.zip").write_bytes(b"")
    (broken / "config.yaml").write_text("algo: [unclosed\n")
    assert ship_model.main([str(broken), "--models", str(models)]) == 2
    assert "not a run config" in capsys.readouterr().err
