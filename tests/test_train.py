"""train: every algorithm on both backends, the run folder, resume, Ctrl-C, parallel envs, bad input."""

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from helpers import ROOT, small_ppo, train_run

from agents import evaluate, runconfig, train
from sumo_env.errors import ConfigError
from sumo_env.scenarios import load_scenario, networks_dir


@pytest.mark.parametrize("backend", ["sumo", "highway"])
@pytest.mark.parametrize("algo", ["ppo", "trpo", "ddpg"])
def test_train_save_load_evaluate(tmp_path, algo, backend):
    scenario = "tiny" if backend == "sumo" else "roundabout"
    small = tmp_path / "small.yml"  # short rollouts: the highway backend steps ~10x slower than SUMO
    small.write_text("hyperparams: {learning_starts: 100}\n" if algo == "ddpg" else "hyperparams: {n_steps: 128}\n")
    run = train_run(tmp_path, algo, "--config", str(small), backend=backend, scenario=scenario)
    for name in ("config.yaml", "model.zip", "monitor.csv", "curve.png", "curve.json", "training.json"):
        assert (run / name).is_file(), name
    assert list((run / "checkpoints").glob("model_*_steps.zip"))
    assert list((run / "tb").iterdir())
    config = yaml.safe_load((run / "config.yaml").read_text())
    assert config["algo"] == algo and config["hyperparams"]["policy_kwargs"]["net_arch"] == [64, 64]
    assert evaluate.main([str(run), "--episodes", "2", "--no-progress"]) == 0
    result = json.loads((run / "eval" / f"{scenario}-{backend}" / "eval.json").read_text())
    assert set(result["indicators"]) == {"collision", "lane_centering", "efficiency", "comfort", "energy"}
    assert result["episodes"] == 2
    assert [r["seed"] for r in result["episode_records"]] == [1_000_000, 1_000_001]  # test family 0, never a training seed
    assert (run / "eval" / f"{scenario}-{backend}" / "eval.md").read_text().count("|") > 20


def test_a_scenario_given_by_path_is_the_same_scenario(tmp_path, monkeypatch):
    """--scenario .../tiny/scenario.toml gets tiny's hyperparameter section and folders named after tiny."""
    monkeypatch.chdir(tmp_path)
    toml = networks_dir() / "tiny" / "scenario.toml"
    assert train.main(["--scenario", str(toml), "--total-timesteps", "256", "--no-progress"]) == 0
    run = tmp_path / "runs" / "tiny-sumo-ppo-s0"
    config = yaml.safe_load((run / "config.yaml").read_text())
    assert config["hyperparams"]["n_steps"] == 256  # tiny's section (the default is 1024)
    assert config["scenario"] == str(toml.resolve())
    assert evaluate.main([str(run), "--episodes", "1", "--no-progress"]) == 0
    assert (run / "eval" / "tiny-sumo" / "eval.json").is_file()


def test_resume_continues_the_step_count(tmp_path):
    run = train_run(tmp_path, "ppo", steps=256)
    assert train.main(["--resume", str(run), "--total-timesteps", "512", "--no-progress"]) == 0
    from stable_baselines3 import PPO

    assert PPO.load(run / "model.zip").num_timesteps == 512
    summary = json.loads((run / "training.json").read_text())
    assert [s["timesteps"] for s in summary["sessions"]] == [256, 512]
    assert (run / "part1.monitor.csv").is_file() and (run / "monitor.csv").is_file()


def test_an_existing_run_is_never_overwritten(tmp_path, capsys):
    run = train_run(tmp_path, "ppo", steps=256)
    before = (run / "model.zip").read_bytes()
    code = train.main(["--scenario", "tiny", "--total-timesteps", "128", "--seed", "1", "--out", str(run), "--no-progress"])
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert "holds a run already" in err and f"--resume {run}" in err and "--force" in err and "\n" not in err
    assert (run / "model.zip").read_bytes() == before
    assert (
        train.main(
            [
                "--scenario",
                "tiny",
                "--total-timesteps",
                "128",
                "--seed",
                "1",
                "--out",
                str(run),
                "--no-progress",
                "--force",
                "--checkpoint-freq",
                "0",
            ]
        )
        == 0
    )
    assert yaml.safe_load((run / "config.yaml").read_text())["seed"] == 1
    assert not (run / "checkpoints").exists()  # the old run's checkpoints went with it; 0 writes none
    assert len(json.loads((run / "training.json").read_text())["sessions"]) == 1  # not merged with the old run's


def test_force_never_deletes_a_folder_that_is_not_a_run(tmp_path, capsys):
    """A user's folder with a training config named config.yaml and an eval/ folder is not a run: --force refuses it."""
    mine = tmp_path / "mine"
    (mine / "eval").mkdir(parents=True)
    (mine / "config.yaml").write_text("hyperparams: {n_steps: 128}\n")
    (mine / "eval" / "notes.txt").write_text("mine\n")
    code = train.main(["--scenario", "tiny", "--total-timesteps", "128", "--out", str(mine), "--force", "--no-progress"])
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert "not a run of train" in err and "\n" not in err
    assert (mine / "config.yaml").read_text() == "hyperparams: {n_steps: 128}\n" and (mine / "eval" / "notes.txt").is_file()
    run = train_run(tmp_path, "ppo", steps=128)
    assert (run / runconfig.RUN_MARKER).is_file()  # what --force recognises a run by
    (run / runconfig.RUN_MARKER).unlink()
    assert runconfig.is_run_folder(run)  # a run made before the marker: its complete run config


def test_resume_skips_a_truncated_checkpoint(tmp_path, capsys):
    run = train_run(tmp_path, "ppo", steps=256)
    newest = run / "checkpoints" / "model_384_steps.zip"
    newest.write_bytes((run / "model.zip").read_bytes()[:500])  # a write cut short, under the final name
    assert train.latest_model(run) == run / "model.zip"
    assert "model_384_steps.zip is incomplete" in capsys.readouterr().err
    (run / "model.zip").write_bytes(b"")
    assert train.latest_model(run).name == "model_256_steps.zip"


@pytest.mark.parametrize(
    "flags, match",
    [
        (["--algo", "trpo"], "--algo trpo contradicts the run's ppo"),
        (["--seed", "3"], "--seed 3 contradicts the run's 0"),
        (["--scenario", "roundabout"], "is not the run's scenario"),
        (["--config", "x.yml"], "--config cannot be combined with --resume"),
        ([], "has 256 steps already"),
    ],
)
def test_resume_refuses_what_contradicts_the_run(tmp_path, flags, match):
    run = train_run(tmp_path, "ppo", steps=256)
    total = ["--total-timesteps", "256"] if not flags else ["--total-timesteps", "512"]
    with pytest.raises(ConfigError, match=match):
        train.train(train.build_parser().parse_args(["--resume", str(run), *total, *flags]))
    assert not (run / "part1.monitor.csv").exists()  # a refused resume leaves the run as it was


@pytest.mark.parametrize(("algo", "vec_env"), [("ppo", "hybrid"), ("ppo", "subproc"), ("trpo", "hybrid")])
def test_two_parallel_envs(tmp_path, algo, vec_env):
    run = train_run(tmp_path, algo, "--n-envs", "2", "--vec-env", vec_env, steps=512)
    config = yaml.safe_load((run / "config.yaml").read_text())
    assert config["n_envs"] == 2 and config["vec_env"] == vec_env
    assert json.loads((run / "training.json").read_text())["timesteps"] == 512
    assert len((run / "monitor.csv").read_text().splitlines()) > 2  # episodes from both envs reached the monitor


@pytest.mark.parametrize("n_envs", ["1", "2"])  # 2: HybridVecEnv, its worker spinning when the signal comes
def test_ctrl_c_saves_the_model(tmp_path, n_envs):
    out = tmp_path / "interrupted"
    cmd = [
        sys.executable,
        "-m",
        "agents.train",
        "--scenario",
        "tiny",
        "--total-timesteps",
        "1000000",
        "--out",
        str(out),
        "--no-progress",
        "--checkpoint-freq",
        "200",
        "--n-envs",
        n_envs,
    ]
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    deadline = time.time() + 120
    while time.time() < deadline and not list(out.glob("checkpoints/*.zip")) and proc.poll() is None:
        time.sleep(0.5)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    output = proc.communicate(timeout=180)[0].decode()
    assert proc.returncode == 130, output
    assert (out / "model.zip").is_file() and "interrupted: model saved" in output
    assert "Traceback" not in output  # the workers were closed cleanly


@pytest.mark.parametrize(
    "content, match",
    [
        ("hyperparams: {learning_rat: 0.1}\n", "unknown hyperparameter.*learning_rat"),
        ("hyperparams: {learning_rate: fast}\n", "hyperparams.learning_rate must be a finite number, got 'fast'"),
        ("hyperparams: {n_steps: -5}\n", "hyperparams.n_steps must be an integer >= 1, got -5"),
        ("hyperparams: {gamma: 1.5}\n", r"hyperparams.gamma must be in \(0, 1\]"),
        ("env: {neighbors: 3}\n", "env.neighbors"),
        ("env: {reward: {colision: -1}}\n", "reward.colision"),
        ("env: {control_period: '0.5'}\n", "control_period must be a number, got '0.5'"),
        ("env: {sumo_safety: 'no'}\n", "sumo_safety must be true or false, got 'no'"),
        ("env: {neighbours: true}\n", "neighbours must be an integer, got True"),
        ("env: {reward: 5}\n", "reward must be a mapping"),
        ("env: {reward: {safe: x}}\n", "reward.safe must be a number, got 'x'"),
        ("env: {scenario: tiny}\n", "set by --backend/--scenario"),
        ("algo: trpo\n", "for algo 'trpo'"),
        ("optimiser: adam\n", "unknown key.*optimiser"),
        ("[unclosed\n", "not valid YAML"),
        ("- a list\n", "expected a mapping at the top level, got list"),
        ("pretrain: {controler: lane-follower}\n", "pretrain.controler"),
        ("pretrain: {dagger_rounds: -1}\n", "dagger_rounds >= 0"),
    ],
)
def test_bad_config_files(tmp_path, content, match):
    path = tmp_path / "c.yml"
    path.write_text(content)
    with pytest.raises(ConfigError, match=match):
        runconfig.build("ppo", "sumo", load_scenario("tiny"), path)


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--scenario", "nowhere"], "train: error: unknown scenario 'nowhere'"),
        (["--total-timesteps", "-5"], r"train: error: --total-timesteps must be in \[0,"),
        (["--checkpoint-freq", "-1"], "train: error: --checkpoint-freq must be >= 0"),
        (["--n-envs", "0"], r"train: error: --n-envs must be in \[1, 64\]"),
        (["--seed", "-1"], r"train: error: --seed must be an integer in \[0, 10,000\)"),
        (["--seed", "10000"], r"train: error: --seed must be an integer in \[0, 10,000\)"),
    ],
)
def test_cli_errors_are_one_line(tmp_path, capsys, argv, match):
    assert (
        train.main(
            [*argv, "--out", str(tmp_path / "x"), "--no-progress"]
            + ([] if "--total-timesteps" in argv else ["--total-timesteps", "10"])
        )
        == 2
    )
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and re.match(match, err), err
    assert not (tmp_path / "x").exists()  # nothing was written


def test_policy_trained_on_sumo_runs_on_highway(tmp_path):
    out = tmp_path / "cross"
    assert (
        train.main(
            [
                "--algo",
                "ppo",
                "--scenario",
                "roundabout",
                "--total-timesteps",
                "128",
                "--out",
                str(out),
                "--config",
                str(small_ppo(tmp_path)),
                "--no-progress",
            ]
        )
        == 0
    )
    assert evaluate.main([str(out), "--backend", "highway", "--episodes", "1", "--no-progress"]) == 0
    result = json.loads((out / "eval" / "roundabout-highway" / "eval.json").read_text())
    assert result["backend"] == "highway" and result["train_backend"] == "sumo" and result["episodes"] == 1


def test_a_run_folder_in_use_by_another_train_is_refused_and_a_stale_lock_is_taken_over(tmp_path, capsys):
    run = tmp_path / "locked"
    run.mkdir()
    (run / train.LOCK_FILE).write_text(f"{os.getppid()}\n")  # a live process holds it
    argv = ["--scenario", "tiny", "--total-timesteps", "128", "--out", str(run), "--no-progress"]
    assert train.main(argv) == 2
    err = capsys.readouterr().err
    assert "being written by another train" in err and "\n" not in err.strip()
    assert not (run / "config.yaml").exists()
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True, check=True)
    (run / train.LOCK_FILE).write_text(dead.stdout)  # its process has exited: the lock is stale
    assert train.main(argv) == 0
    assert (run / "model.zip").is_file() and not (run / train.LOCK_FILE).exists()


def test_resume_without_a_total_keeps_the_runs_own_target_and_a_failed_new_run_leaves_no_stub(tmp_path):
    run = train_run(tmp_path, "ppo", steps=256)
    config = yaml.safe_load((run / "config.yaml").read_text())
    config["total_timesteps"] = 384  # the target the run recorded (e.g. a run cut short by the end of a session)
    (run / "config.yaml").write_text(yaml.safe_dump(config))
    assert train.main(["--resume", str(run), "--no-progress"]) == 0
    assert yaml.safe_load((run / "config.yaml").read_text())["total_timesteps"] == 384
    stub = tmp_path / "stub"
    bad = tmp_path / "bad.yml"
    bad.write_text("hyperparams: {n_steps: 1, batch_size: 1}\n")  # refused by PPO when the model is built
    assert train.main(["--scenario", "tiny", "--config", str(bad), "--out", str(stub), "--no-progress"]) == 2
    assert not stub.exists()


@pytest.mark.parametrize(
    "flags, config, match",
    [
        (["--torch-threads", "100000"], None, r"--torch-threads must be in \[1, "),
        ([], "hyperparams: {policy_kwargs: {net_arch: [100000, 100000]}}\n", "net_arch .* is too large"),
        ([], "hyperparams: {policy_kwargs: {net_arch: {pi: [64] , vf: [8192]}}}\n", "is too large"),
    ],
)
def test_resources_that_would_crash_or_exhaust_the_machine_are_bounded(tmp_path, capsys, flags, config, match):
    extra = list(flags)
    if config is not None:
        (tmp_path / "big.yml").write_text(config)
        extra += ["--config", str(tmp_path / "big.yml")]
    out = tmp_path / "run"
    assert train.main(["--scenario", "tiny", "--total-timesteps", "64", "--out", str(out), "--no-progress", *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert re.search(match, err) and "\n" not in err
    assert not out.exists()


def test_the_lock_of_a_zombie_train_is_stale(monkeypatch, tmp_path):
    """A train that crashed (segfault) but was not reaped yet still answers kill(0): its lock is taken over."""
    zombie = subprocess.Popen([sys.executable, "-c", "pass"])
    time.sleep(1.0)  # exited, not reaped: a zombie
    (tmp_path / train.LOCK_FILE).write_text(f"{zombie.pid}\n")
    with train.run_lock(tmp_path):
        assert (tmp_path / train.LOCK_FILE).read_text().strip() == str(os.getpid())
    zombie.wait()


def test_validation_keeps_the_best_model_records_seeds_and_goes_on_after_resume(tmp_path):
    """--eval-freq: validation.json's history (steps, score, the episodes' own seeds), best/ as a run folder evaluate
    reads, and a resumed run that appends to the history instead of starting a new best from scratch."""
    from agents import seeds

    run = train_run(tmp_path, "ppo", "--eval-freq", "128", "--eval-episodes", "2", steps=256)
    validation = json.loads((run / "validation.json").read_text())
    assert [r["steps"] for r in validation["history"]] == [128, 256]
    assert all(r["seeds"] == [seeds.validation_seed(0, 0), seeds.validation_seed(0, 1)] for r in validation["history"])
    assert validation["best"] == max(validation["history"], key=lambda r: r["driving_score"])
    assert (run / "best" / "model.zip").is_file() and (run / "best" / "config.yaml").is_file()
    assert evaluate.main([str(run / "best"), "--episodes", "1", "--no-progress", "--out", str(tmp_path / "ev")]) == 0
    best_before = (run / "best" / "model.zip").read_bytes()
    assert train.main(["--resume", str(run), "--total-timesteps", "384", "--no-progress"]) == 0
    after = json.loads((run / "validation.json").read_text())
    steps = [r["steps"] for r in after["history"]]
    assert steps[:2] == [128, 256] and len(steps) > 2 and steps == sorted(steps)  # appended (PPO ends on a rollout)
    if after["history"][-1]["driving_score"] <= validation["best"]["driving_score"]:
        assert (run / "best" / "model.zip").read_bytes() == best_before  # not replaced by a worse model


def test_shipped_configs_are_selectable_by_name_from_any_folder(tmp_path, monkeypatch, capsys):
    """--config teacher names agents/configs/teacher.yml, as it must from a wheel install (no checkout beside it)."""
    monkeypatch.chdir(tmp_path)
    assert runconfig.config_path("scratch") == runconfig.CONFIGS_DIR / "scratch.yml"
    assert runconfig.config_path("scratch.yml") == runconfig.CONFIGS_DIR / "scratch.yml"
    mine = tmp_path / "scratch.yml"  # a file of the user's own comes first
    mine.write_text("hyperparams: {n_steps: 64}\n")
    assert runconfig.config_path("scratch.yml") == Path("scratch.yml")
    mine.unlink()
    scenario = load_scenario("tiny")
    config = runconfig.build("ppo", "sumo", scenario, "scratch-lagrangian")
    assert config.lagrangian is not None and config.env["reward"]["collision"] == -100.0
    assert train.main(["--scenario", "tiny", "--config", "no-such-recipe", "--out", str(tmp_path / "r"), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert "no shipped config of that name" in err and "teacher" in err and "\n" not in err
    assert train.main(["--scenario", "tiny", "--config", "scratch-lagrangian-folowing", "--no-progress"]) == 2
    assert "closest: scratch-lagrangian-following" in capsys.readouterr().err


def test_every_run_option_default_has_one_source_and_the_help_says_it():
    """train.DEFAULTS takes RunConfig's field defaults, and each flag's help text gives the default the run will use."""
    import dataclasses

    from agents.runconfig import RunConfig

    fields = {f.name: f.default for f in dataclasses.fields(RunConfig)}
    helps = {a.dest: a.help for a in train.build_parser()._actions}
    for name, value in train.DEFAULTS.items():
        if name in fields and fields[name] is not dataclasses.MISSING:
            assert value == fields[name], name
        assert f"default {value}" in helps[name], (name, helps[name])


def test_a_log_std_per_action_dimension_starts_the_gaussian_there(tmp_path):
    """policy_kwargs.log_std_init as [throttle, steering]: the saved model's exploration std is that per dimension."""
    (tmp_path / "std.yml").write_text("hyperparams: {n_steps: 64, policy_kwargs: {log_std_init: [-0.5, -3.0]}}\n")
    run = train_run(tmp_path, "trpo", "--config", str(tmp_path / "std.yml"), steps=64)
    from sb3_contrib import TRPO

    log_std = TRPO.load(run / "model.zip", device="cpu").policy.log_std.detach().numpy()
    assert log_std.shape == (2,) and log_std[0] > -1.0 and log_std[1] < -2.5  # one update moves them little


def test_an_action_mean_per_dimension_starts_the_gaussian_there(tmp_path):
    """policy_kwargs.action_mean_init as [throttle, steering]: the untrained policy's mean action is that (the action
    layer's bias), and SB3 never sees the project's key."""
    import torch

    (tmp_path / "mean.yml").write_text(
        "hyperparams: {n_steps: 64, learning_rate: 1.0e-9, policy_kwargs: {action_mean_init: [0.3, -0.1]}}\n"
    )
    run = train_run(tmp_path, "ppo", "--config", str(tmp_path / "mean.yml"), steps=64)
    from stable_baselines3 import PPO

    model = PPO.load(run / "model.zip", device="cpu")
    obs = torch.as_tensor(np.zeros((1, *model.observation_space.shape), dtype=np.float32))
    mean = model.policy.get_distribution(obs).distribution.mean.detach().numpy()[0]
    assert mean == pytest.approx([0.3, -0.1], abs=0.05)
    assert "action_mean_init" not in model.policy_kwargs


def test_the_social_attention_extractor_ignores_the_neighbours_order_and_the_absent_rows(tmp_path):
    """policy_kwargs.features_extractor: social-attention trains (TRPO, whose update differentiates twice), saves and
    loads, and its features do not change when the neighbour rows are permuted or an absent row is filled."""
    import torch

    (tmp_path / "att.yml").write_text(
        "hyperparams: {n_steps: 64, batch_size: 64, policy_kwargs: {features_extractor: social-attention}}\n"
        "env: {observation: following}\n"
    )
    run = train_run(tmp_path, "trpo", "--config", str(tmp_path / "att.yml"), steps=64)  # TRPO: a second derivative
    from sb3_contrib import TRPO

    from agents.extractors import SocialAttention

    extractor = TRPO.load(run / "model.zip", device="cpu").policy.features_extractor
    assert isinstance(extractor, SocialAttention) and extractor.ego_rows == 4  # ego + the following obs' 3 rows
    rng = np.random.default_rng(0)
    obs = rng.uniform(-1, 1, size=(3, *extractor._observation_space.shape)).astype(np.float32)
    obs[:, 4:, 0] = 1.0  # every neighbour present
    obs[:, -1, 0] = 0.0  # but the last
    permuted = obs.copy()
    permuted[:, 4:-1] = obs[:, 4:-1][:, ::-1]
    filled = obs.copy()
    filled[:, -1, 1:] = 0.7  # what an absent row holds is not read
    with torch.no_grad():
        features = [extractor(torch.as_tensor(o)).numpy() for o in (obs, permuted, filled)]
    assert np.allclose(features[0], features[1], atol=1e-5) and np.allclose(features[0], features[2], atol=1e-6)
    obs[:, 4, 1] += 0.5  # a present neighbour moves: the features do
    with torch.no_grad():
        assert not np.allclose(extractor(torch.as_tensor(obs)).numpy(), features[0], atol=1e-4)


@pytest.mark.parametrize(
    "key, algo, value, match",
    [
        ("features_extractor", "ppo", "attention", "features_extractor must be one of"),
        ("action_mean_init", "ppo", "[0.3]", "a list of 2"),
        ("action_mean_init", "ppo", "0.3", "a list of 2"),
        ("action_mean_init", "ppo", "[2.0, 0.0]", r"actions in \[-1, 1\]"),
        ("action_mean_init", "ddpg", "[0.3, 0.0]", "needs a Gaussian policy with 2 action dimensions"),
        ("log_std_init", "ppo", "[-0.5]", "a list of 2"),
        ("log_std_init", "ppo", "[-0.5, x]", r"a number in \[-20, 2\]"),
        ("log_std_init", "ppo", "50", r"a number in \[-20, 2\]"),
        ("log_std_init", "sac", "[-0.5, -3.0]", "needs a Gaussian policy with 2 action dimensions"),
    ],
)
def test_a_wrong_per_action_policy_start_is_one_line(tmp_path, capsys, key, algo, value, match):
    (tmp_path / "start.yml").write_text(f"hyperparams: {{policy_kwargs: {{{key}: {value}}}}}\n")
    out = tmp_path / "run"
    args = ["--algo", algo, "--scenario", "tiny", "--config", str(tmp_path / "start.yml"), "--out", str(out)]
    assert train.main([*args, "--total-timesteps", "64", "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert re.search(match, err) and "\n" not in err
    assert not out.exists()


def test_init_from_starts_the_policy_from_a_trained_model_and_refuses_what_does_not_fit(tmp_path):
    """Fine-tuning a trained model on another recipe (e.g. a price per violation once the policy drives): the new
    run's policy is the model's, the run records where it started; another algorithm, observation, steering, or a
    missing model or config is one line, and resume or a warm start cannot be combined with it."""
    import torch

    source = train_run(tmp_path, "ppo", steps=128)
    reward = tmp_path / "reward.yml"
    reward.write_text("env: {reward: {right_of_way: -50.0}}\n")
    out = tmp_path / "tuned"

    def run(*flags):
        return train.train(train.build_parser().parse_args(["--scenario", "tiny", "--no-progress", *flags]))

    run("--init-from", str(source), "--config", str(reward), "--total-timesteps", "0", "--out", str(out))
    assert yaml.safe_load((out / "config.yaml").read_text())["init_from"] == str(source)
    from stable_baselines3 import PPO

    before = PPO.load(source / "model.zip", device="cpu").policy.state_dict()
    after = PPO.load(out / "model.zip", device="cpu").policy.state_dict()
    assert all(torch.equal(before[k], after[k]) for k in before)
    narrow = _write(tmp_path / "narrow.yml", "hyperparams: {policy_kwargs: {init_from_log_std: [-2.5, -3.0]}}")
    run("--init-from", str(source), "--config", narrow, "--total-timesteps", "0", "--out", str(tmp_path / "narrow"))
    copied = PPO.load(tmp_path / "narrow" / "model.zip", device="cpu").policy.state_dict()
    assert torch.allclose(copied["log_std"], torch.tensor([-2.5, -3.0]))  # the copy goes on with this exploration
    assert all(torch.equal(before[k], copied[k]) for k in before if k != "log_std")
    with pytest.raises(ConfigError, match="init_from_log_std .* it needs --init-from"):
        run("--config", narrow, "--total-timesteps", "128", "--out", str(tmp_path / "refused"))
    for flags, match in (
        (["--algo", "trpo"], "a PPO model, not TRPO"),
        (["--config", _write(tmp_path / "o.yml", "env: {observation: extended}")], "observation 'table1' \\(here 'extended'\\)"),
        (["--config", _write(tmp_path / "s.yml", "env: {steering_mode: offset}")], "steering_mode 'lateral'"),
        (["--config", _write(tmp_path / "p.yml", "pretrain: {steps: 100}")], "cannot be combined with pretrain"),
    ):
        with pytest.raises(ConfigError, match=match):
            run("--init-from", str(source), "--total-timesteps", "128", "--out", str(tmp_path / "refused"), *flags)
        assert not (tmp_path / "refused").exists()  # a refused new run leaves no stub
    bare = tmp_path / "bare"
    bare.mkdir()
    (bare / "model.zip").write_bytes((source / "model.zip").read_bytes())
    for given, match in ((tmp_path / "none", "no model there"), (bare, "no config.yaml beside it")):
        with pytest.raises(ConfigError, match=match):
            run("--init-from", str(given), "--total-timesteps", "128", "--out", str(tmp_path / "refused"))
    with pytest.raises(ConfigError, match="--init-from cannot be combined with --resume"):
        args = ["--resume", str(out), "--total-timesteps", "256", "--init-from", str(source)]
        train.train(train.build_parser().parse_args(args))


def _write(path: Path, text: str) -> str:
    path.write_text(text + "\n")
    return str(path)


def test_a_config_file_starts_from_its_base(tmp_path, monkeypatch):
    """`base:` merges a file over another one: nested sections key by key, null removes the base's value."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "parent.yml").write_text(
        "hyperparams: {n_steps: 64, batch_size: 32, learning_rate: 1.0e-4}\n"
        "env: {reward: {collision: -50.0, progress: 5.0}}\n"
        "lagrangian: {cost_limit: 0.02, max_multiplier: 4.0}\n"
    )
    sub = tmp_path / "recipes"
    sub.mkdir()
    (sub / "child.yml").write_text(
        "base: ../parent.yml\nhyperparams: {n_steps: 128, learning_rate: null}\nenv: {reward: {collision: -100.0}}\n"
    )
    data = runconfig.read_config_file(sub / "child.yml")
    assert data == {
        "hyperparams": {"n_steps": 128, "batch_size": 32},
        "env": {"reward": {"collision": -100.0, "progress": 5.0}},
        "lagrangian": {"cost_limit": 0.02, "max_multiplier": 4.0},
    }
    config = runconfig.build("ppo", "sumo", load_scenario("tiny"), sub / "child.yml")
    default_lr = runconfig.default_hyperparams("ppo", "tiny").get("learning_rate")
    assert config.hyperparams["n_steps"] == 128 and config.hyperparams.get("learning_rate") == default_lr
    assert config.env["reward"]["collision"] == -100.0 and config.env["reward"]["progress"] == 5.0
    assert config.lagrangian.cost_limit == 0.02 and config.lagrangian.max_multiplier == 4.0
    (sub / "grandchild.yml").write_text("base: child\nlagrangian: null\n")  # a sibling named without .yml
    assert runconfig.read_config_file(sub / "grandchild.yml")["hyperparams"] == {"n_steps": 128, "batch_size": 32}
    assert runconfig.build("ppo", "sumo", load_scenario("tiny"), sub / "grandchild.yml").lagrangian is None
    shipped = runconfig.build("ppo", "sumo", load_scenario("tiny"), {"base": "scratch-lagrangian", "env": {"neighbours": 4}})
    assert shipped.lagrangian is not None and shipped.env["neighbours"] == 4  # a shipped base by name, from a mapping


@pytest.mark.parametrize(
    "files, match",
    [
        ({"c.yml": "base: 5\n"}, "c.yml: 'base' must be a config's name or path, got 5"),
        ({"c.yml": "base: nowhere\n"}, "c.yml: base 'nowhere': config file nowhere: no such file"),
        ({"c.yml": "base: c.yml\n"}, "c.yml: base .*c.yml is already in its own chain of bases"),
        ({"c.yml": "base: d\n", "d.yml": "base: c\n"}, "d.yml: base .*c.yml is already in its own chain"),
        ({"c.yml": "base: d\n", "d.yml": "optimiser: adam\n"}, r"d.yml: unknown key\(s\) optimiser"),
        ({"c.yml": "base: d\nenv: 5\n", "d.yml": "env: {neighbours: 4}\n"}, "c.yml: 'env' must be a mapping, got 5"),
        ({"c.yml": "base: d\n", "d.yml": "[unclosed\n"}, "config file .*d.yml: not valid YAML"),
        ({"c.yml": "base: d\nhyperparams: {n_steps: -5}\n", "d.yml": ""}, "hyperparams.n_steps must be an integer >= 1"),
    ],
)
def test_bad_bases_are_one_line_errors(tmp_path, monkeypatch, files, match):
    monkeypatch.chdir(tmp_path)
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    with pytest.raises(ConfigError, match=match) as info:
        runconfig.build("ppo", "sumo", load_scenario("tiny"), tmp_path / "c.yml")
    assert "\n" not in str(info.value)


def test_a_chain_of_bases_deeper_than_the_bound_is_refused(tmp_path):
    for i in range(runconfig.MAX_BASE_DEPTH + 2):
        (tmp_path / f"c{i}.yml").write_text(f"base: c{i + 1}\n" if i <= runconfig.MAX_BASE_DEPTH else "")
    with pytest.raises(ConfigError, match=f"more than {runconfig.MAX_BASE_DEPTH} bases deep"):
        runconfig.read_config_file(tmp_path / "c0.yml")
    (tmp_path / f"c{runconfig.MAX_BASE_DEPTH}.yml").write_text("")  # one fewer: accepted
    assert runconfig.read_config_file(tmp_path / "c0.yml") == {}
