"""A tiny sweep on a local Ray instance: results table, best config, a failing trial."""

import pytest
import yaml

from agents import runconfig, sweep
from sumo_env.errors import ConfigError
from sumo_env.scenarios import load_scenario

ray = pytest.importorskip("ray")


def test_grid_expansion_and_bad_grids(tmp_path):
    grid_file = tmp_path / "g.yml"
    grid_file.write_text("algo: ppo\ngrid:\n  hyperparams.learning_rate: [0.001, 0.01]\n  env.reward.collision: [-5, -10]\n")
    configs = sweep.configurations(sweep.load_grid(grid_file))
    assert len(configs) == 4
    assert configs[1]["hyperparams"]["learning_rate"] == 0.001 and configs[1]["env"]["reward"]["collision"] == -10
    grid_file.write_text("grid:\n  learning_rate: [1]\n")
    with pytest.raises(ConfigError, match="'learning_rate' must be"):
        sweep.load_grid(grid_file)
    for content, match in [
        ("seeds: 3\n", "seeds must be a non-empty list"),
        ("seeds: []\n", "non-empty list"),
        ("seeds: [0, 0]\n", "a seed twice"),
        ("grid:\n  1: [2]\n", "grid key 1 must be"),
        ("grid:\n  null: [2]\n", "grid key None must be"),
    ]:
        grid_file.write_text(content)
        with pytest.raises(ConfigError, match=match):
            sweep.load_grid(grid_file)
    grid_file.write_text("trials: 3\n")
    with pytest.raises(ConfigError, match="unknown key.*trials"):
        sweep.load_grid(grid_file)


@pytest.mark.slow
def test_tiny_sweep_on_local_ray(tmp_path):
    grid_file = tmp_path / "tiny.yml"
    grid_file.write_text(
        "backend: sumo\nscenario: tiny\ntotal_timesteps: 256\nepisodes: 2\nseeds: [0]\nalgo: ppo\n"
        "grid:\n  hyperparams.n_steps: [64, 128, 1]\n"  # one step a rollout: PPO refuses it when the trial builds the model
    )
    out = tmp_path / "out"
    assert sweep.main([str(grid_file), "--out", str(out), "--num-cpus", "2"]) == 0
    text = (out / "results.md").read_text().replace("**", "")  # the best row is in bold
    assert "| hyperparams.n_steps=64 | 1 | 0 |" in text and "| hyperparams.n_steps=128 | 1 | 0 |" in text
    assert "hyperparams.n_steps=1 " in text and "Failed trials:" in text and "hyperparameters refused by PPO" in text
    best = yaml.safe_load((out / "best.yml").read_text())
    assert best["algo"] == "ppo" and best["hyperparams"]["n_steps"] in (64, 128)
    config = runconfig.build("ppo", "sumo", load_scenario("tiny"), out / "best.yml")  # usable by train --config
    assert config.hyperparams["n_steps"] == best["hyperparams"]["n_steps"]


def test_a_bad_grid_point_is_refused_before_ray_starts(tmp_path):
    grid_file = tmp_path / "typo.yml"
    grid_file.write_text("scenario: tiny\nseeds: [0]\ngrid:\n  hyperparams.learning_rat: [0.1]\n")
    with pytest.raises(ConfigError, match="configuration hyperparams.learning_rat=0.1 .*unknown hyperparameter"):
        sweep.sweep(grid_file, tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_pretrain_grid_keys_reach_the_trial_config(tmp_path):
    from agents.sweep import _config_file, configurations, load_grid

    path = tmp_path / "grid.yaml"
    path.write_text(
        "algo: ppo\npretrain: {steps: 100}\ngrid:\n  pretrain.dagger_rounds: [0, 2]\n  env.reward.collision: [-20.0]\n"
    )
    configs = configurations(load_grid(path))
    assert [c["pretrain"] for c in configs] == [{"steps": 100, "dagger_rounds": 0}, {"steps": 100, "dagger_rounds": 2}]
    assert _config_file(configs[1])["pretrain"]["dagger_rounds"] == 2 and configs[1]["env"]["reward"]["collision"] == -20.0
    plain = tmp_path / "plain.yaml"
    plain.write_text("algo: ppo\ngrid:\n  hyperparams.learning_rate: [0.001]\n")
    assert "pretrain" not in _config_file(configurations(load_grid(plain))[0])


@pytest.mark.parametrize(
    "content, match",
    [
        ("total_timesteps: lots\n", "total_timesteps must be an integer >= 0, got 'lots'"),
        ("backend: carla\nscenario: tiny\n", "unknown backend 'carla'"),
        ("grid: [1, 2]\n", "grid must be a mapping"),
    ],
)
def test_bad_sweep_files_are_one_line_errors_before_ray_starts(tmp_path, capsys, content, match):
    path = tmp_path / "bad.yml"
    path.write_text(content)
    assert sweep.main([str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert match in err and "\n" not in err


@pytest.mark.slow
def test_an_interrupted_sweep_keeps_its_finished_trials_and_resumes(tmp_path):
    import json
    import os
    import signal
    import subprocess
    import sys
    import time

    grid_file = tmp_path / "g.yml"
    grid_file.write_text("backend: sumo\nscenario: tiny\ntotal_timesteps: 256\nepisodes: 1\nseeds: [0, 1, 2, 3]\nalgo: ppo\n")
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "agents.sweep", str(grid_file), "--out", str(out), "--num-cpus", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env={**os.environ, "PYTHONUNBUFFERED": "1"})
    deadline = time.time() + 600  # Ray's start and the first trial: 240 s was too short on a loaded 2-core machine
    while time.time() < deadline and not ((out / "trials.jsonl").is_file() and (out / "trials.jsonl").read_text().strip()):
        time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr.decode()[-2000:]
    done = [json.loads(line) for line in (out / "trials.jsonl").read_text().splitlines()]
    assert 1 <= len(done) < 4 and "not run yet" in (out / "results.md").read_text()
    assert sweep.main([str(grid_file), "--out", str(out)]) == 2  # no silent overwrite
    assert sweep.main([str(grid_file), "--out", str(out), "--resume", "--num-cpus", "1"]) == 0
    keys = [json.loads(line)["key"] for line in (out / "trials.jsonl").read_text().splitlines()]
    grid = sweep.load_grid(grid_file)
    assert sorted(keys) == sorted(sweep.trial_key(sweep.configurations(grid)[0], s, grid) for s in range(4))  # each once


def test_trial_keys_follow_the_content_not_the_place_in_the_grid(tmp_path):
    grid_file = tmp_path / "g.yml"
    grid_file.write_text("seeds: [0, 1]\ngrid:\n  hyperparams.learning_rate: [0.001, 0.01]\n")
    grid = sweep.load_grid(grid_file)
    before = {c["name"]: sweep.trial_key(c, 0, grid) for c in sweep.configurations(grid)}
    grid_file.write_text("seeds: [0, 1]\ngrid:\n  hyperparams.learning_rate: [0.0003, 0.01, 0.001]\n")  # a new point first
    grid = sweep.load_grid(grid_file)
    after = {c["name"]: sweep.trial_key(c, 0, grid) for c in sweep.configurations(grid)}
    assert after["hyperparams.learning_rate=0.001"] == before["hyperparams.learning_rate=0.001"]
    assert after["hyperparams.learning_rate=0.01"] == before["hyperparams.learning_rate=0.01"]
    assert after["hyperparams.learning_rate=0.0003"] not in before.values()
    config = sweep.configurations(grid)[0]
    assert sweep.trial_key(config, 0, grid) != sweep.trial_key(config, 1, grid)
    grid_file.write_text("total_timesteps: 5000\nseeds: [0, 1]\ngrid:\n  hyperparams.learning_rate: [0.001]\n")
    longer = sweep.load_grid(grid_file)  # another budget is another trial
    assert sweep.trial_key(sweep.configurations(longer)[0], 0, longer) != before["hyperparams.learning_rate=0.001"]


def test_a_grid_that_lists_a_value_twice_is_refused(tmp_path):
    grid_file = tmp_path / "g.yml"
    grid_file.write_text("scenario: tiny\nseeds: [0]\ngrid:\n  hyperparams.learning_rate: [0.001, 0.001]\n")
    with pytest.raises(ConfigError, match="same configuration"):
        sweep.sweep(grid_file, tmp_path / "out")
