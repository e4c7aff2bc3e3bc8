"""Smoke tests of train / evaluate / compare with tiny step counts (the real runs are in tools/train_bench.py)."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from agents import compare, evaluate, train
from agents.envs import EVAL_SEED_BASE, eval_seed
from agents.runconfig import resolve
from sumo_env.errors import ConfigError

ROOT = Path(__file__).resolve().parents[1]


def _train(tmp_path, algo, *extra, steps=256, backend="sumo", scenario="tiny"):
    out = tmp_path / f"{algo}-{backend}"
    code = train.main(["--backend", backend, "--algo", algo, "--scenario", scenario, "--total-timesteps", str(steps),
                       "--out", str(out), "--no-progress", "--checkpoint-freq", "128", *extra])  # fmt: skip
    assert code == 0
    return out


@pytest.mark.parametrize("backend", ["sumo", "highway"])
@pytest.mark.parametrize("algo", ["ppo", "trpo", "ddpg"])
def test_train_save_load_evaluate(tmp_path, algo, backend):
    scenario = "tiny" if backend == "sumo" else "roundabout"
    small = tmp_path / "small.yml"  # short rollouts: the highway backend steps ~10x slower than SUMO
    small.write_text("hyperparams: {learning_starts: 100}\n" if algo == "ddpg" else "hyperparams: {n_steps: 128}\n")
    run = _train(tmp_path, algo, "--config", str(small), backend=backend, scenario=scenario)
    for name in ("config.yaml", "model.zip", "monitor.csv", "curve.png", "curve.json", "training.json"):
        assert (run / name).is_file(), name
    assert list((run / "checkpoints").glob("model_*_steps.zip"))
    assert list((run / "tb").iterdir())
    config = yaml.safe_load((run / "config.yaml").read_text())
    assert config["algo"] == algo and config["hyperparams"]["policy_kwargs"]["net_arch"] == [64, 64]
    assert evaluate.main([str(run), "--episodes", "2", "--no-progress"]) == 0
    result = json.loads((run / "eval" / f"{scenario}-{backend}" / "eval.json").read_text())
    assert set(result["indicators"]) == {"collision", "lane_centering", "efficiency", "comfort", "energy"}
    assert result["episodes"] == 2 and 0.0 <= result["total"] <= 1.0
    assert all(r["seed"] >= EVAL_SEED_BASE for r in result["episode_records"])  # never a training seed
    assert (run / "eval" / f"{scenario}-{backend}" / "eval.md").read_text().count("|") > 20


def test_compare_table_and_chart(tmp_path):
    runs = [_train(tmp_path / f"s{s}", "ppo", "--seed", str(s)) for s in (0, 1)]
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


def test_resume_continues_the_step_count(tmp_path):
    run = _train(tmp_path, "ppo", steps=256)
    assert train.main(["--resume", str(run), "--total-timesteps", "512", "--no-progress"]) == 0
    from stable_baselines3 import PPO

    assert PPO.load(run / "model.zip").num_timesteps == 512
    summary = json.loads((run / "training.json").read_text())
    assert [s["timesteps"] for s in summary["sessions"]] == [256, 512]
    assert (run / "part1.monitor.csv").is_file() and (run / "monitor.csv").is_file()


@pytest.mark.parametrize(("algo", "vec_env"), [("ppo", "hybrid"), ("ppo", "subproc"), ("trpo", "hybrid")])
def test_two_parallel_envs(tmp_path, algo, vec_env):
    run = _train(tmp_path, algo, "--n-envs", "2", "--vec-env", vec_env, steps=512)
    config = yaml.safe_load((run / "config.yaml").read_text())
    assert config["n_envs"] == 2 and config["vec_env"] == vec_env
    assert json.loads((run / "training.json").read_text())["timesteps"] == 512
    assert len((run / "monitor.csv").read_text().splitlines()) > 2  # episodes from both envs reached the monitor


def test_hybrid_vec_env_matches_single_envs_and_restores_cpu_affinity():
    import numpy as np

    from agents.envs import env_factory, make_env
    from agents.vecenv import HybridVecEnv

    before = os.sched_getaffinity(0)
    venv = HybridVecEnv([env_factory("sumo", "tiny", {}, rank=i) for i in range(2)])
    try:
        venv.seed(5)
        obs = venv.reset()
        assert obs.shape == (2, *venv.observation_space.shape)
        assert venv.get_attr("render_mode") == [None, None] and len(venv.env_method("get_wrapper_attr", "spec")) == 2
        actions = np.zeros((2, 2), dtype=np.float32)
        stepped, rewards, dones, infos = venv.step(actions)
        assert stepped.shape == obs.shape and rewards.shape == (2,) and len(infos) == 2
    finally:
        venv.close()
    assert os.sched_getaffinity(0) == before
    for k in range(2):  # env k got seed 5 + k, as SubprocVecEnv does it
        env = make_env("sumo", "tiny")
        try:
            single, _ = env.reset(seed=5 + k)
        finally:
            env.close()
        np.testing.assert_array_equal(obs[k], single)


@pytest.mark.parametrize("n_envs", ["1", "2"])  # 2: HybridVecEnv, its worker spinning when the signal comes
def test_ctrl_c_saves_the_model(tmp_path, n_envs):
    out = tmp_path / "interrupted"
    cmd = [sys.executable, "-m", "agents.train", "--scenario", "tiny", "--total-timesteps", "1000000",
           "--out", str(out), "--no-progress", "--checkpoint-freq", "200", "--n-envs", n_envs]  # fmt: skip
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


def test_model_from_another_observation_space_is_refused(tmp_path):
    config = tmp_path / "small.yml"
    config.write_text("env: {neighbours: 2}\n")
    run = _train(tmp_path, "ppo", "--config", str(config))
    lone = tmp_path / "lone"
    lone.mkdir()
    (run / "model.zip").rename(lone / "model.zip")  # no config.yaml beside it: the env takes its defaults
    with pytest.raises(ConfigError, match=r"trained on observation space .*\(3, 7\).*\(9, 7\)"):
        evaluate.evaluate(evaluate.build_parser().parse_args([str(lone / "model.zip"), "--algo", "ppo", "--scenario", "tiny"]))
    assert evaluate.main([str(lone / "model.zip"), "--algo", "ppo", "--scenario", "tiny"]) == 2


@pytest.mark.parametrize(
    "content, match",
    [
        ("hyperparams: {learning_rat: 0.1}\n", "unknown hyperparameter.*learning_rat"),
        ("env: {neighbors: 3}\n", "env.neighbors"),
        ("env: {reward: {colision: -1}}\n", "env.reward.colision"),
        ("env: {scenario: tiny}\n", "set by --backend/--scenario"),
        ("algo: trpo\n", "for algo 'trpo'"),
        ("optimiser: adam\n", "unknown key.*optimiser"),
        ("[unclosed\n", "not valid YAML"),
        ("pretrain: {controler: lane-follower}\n", "pretrain.controler"),
        ("pretrain: {dagger_rounds: -1}\n", "dagger_rounds >= 0"),
    ],
)
def test_bad_config_files(tmp_path, content, match):
    path = tmp_path / "c.yml"
    path.write_text(content)
    with pytest.raises(ConfigError, match=match):
        resolve("ppo", "tiny", path)


def test_cli_errors_are_one_line(tmp_path, capsys):
    assert train.main(["--scenario", "nowhere", "--out", str(tmp_path / "x"), "--total-timesteps", "10"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("train: error: unknown scenario 'nowhere'") and "\n" not in err
    assert evaluate.main([str(tmp_path / "missing")]) == 2
    assert "no model at" in capsys.readouterr().err


def test_eval_seeds_are_disjoint_from_training_seeds():
    assert eval_seed(0, 0) == EVAL_SEED_BASE
    assert len({eval_seed(s, k) for s in range(5) for k in range(50)}) == 250
    with pytest.raises(ConfigError, match="--seed must be"):
        train.train(train.build_parser().parse_args(["--seed", str(EVAL_SEED_BASE), "--scenario", "tiny"]))


def test_policy_trained_on_sumo_runs_on_highway(tmp_path):
    out = tmp_path / "cross"
    assert train.main(["--algo", "ppo", "--scenario", "roundabout", "--total-timesteps", "128", "--out", str(out),
                       "--no-progress"]) == 0  # fmt: skip
    assert evaluate.main([str(out), "--backend", "highway", "--episodes", "1", "--no-progress"]) == 0
    result = json.loads((out / "eval" / "roundabout-highway" / "eval.json").read_text())
    assert result["backend"] == "highway" and result["train_backend"] == "sumo" and result["episodes"] == 1


def test_pretraining_runs_dagger_rounds_and_resets_exploration(tmp_path):
    config = tmp_path / "bc.yml"
    config.write_text("pretrain: {steps: 200, epochs: 5, dagger_rounds: 1, log_std: -2.0}\nhyperparams: {n_steps: 64}\n")
    run = _train(tmp_path, "ppo", "--config", str(config), "--n-envs", "2", steps=128)  # demos on the in-process env
    summary = json.loads((run / "training.json").read_text())["pretrain"]
    assert [r["driver"] for r in summary["rounds"]] == ["lane-follower", "clone"]
    assert all(r["steps"] >= 200 for r in summary["rounds"])
    assert yaml.safe_load((run / "config.yaml").read_text())["pretrain"]["dagger_rounds"] == 1
    from stable_baselines3 import PPO

    model = PPO.load(run / "model.zip", device="cpu")
    assert float(model.policy.log_std.detach().max()) < -1.5  # exploration std reset to exp(-2), moved little by one update


@pytest.mark.parametrize("algo", ["ppo", "trpo", "ddpg"])
def test_fit_clones_actions_and_returns(algo):
    import gymnasium as gym
    import numpy as np
    import torch

    from agents.pretrain import PretrainConfig, fit
    from agents.runconfig import algorithm_class

    space = gym.spaces.Box(-1.0, 1.0, (9, 7), np.float32)
    env = gym.make("Pendulum-v1")  # any env: the spaces are overridden below
    env.observation_space, env.action_space = space, gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
    model = algorithm_class(algo)("MlpPolicy", env, device="cpu", seed=0, policy_kwargs={"net_arch": [64, 64]})
    rng = np.random.default_rng(0)
    obs = rng.uniform(-1, 1, (2000, 9, 7)).astype(np.float32)
    actions = np.stack([np.tanh(2 * obs[:, 0, 3]), 0.5 * obs[:, 0, 6]], axis=1).astype(np.float32)  # a smooth "controller"
    returns = (10 * obs[:, 0, 3]).astype(np.float32)
    demos = {"obs": obs, "actions": actions, "returns": returns}

    def actor_error() -> float:
        pred = np.stack([model.predict(o, deterministic=True)[0] for o in obs[:200]])
        return float(np.mean((pred - actions[:200]) ** 2))

    before = actor_error()
    losses = fit(model, demos, PretrainConfig(epochs=30, log_std=-1.0), seed=0)
    assert actor_error() < 0.1 * before and losses["actor"] < 0.01
    assert losses["critic"] < 0.1  # values (scaled by the mean |return|) fitted too
    if algo == "ddpg":  # targets follow the cloned networks
        with torch.no_grad():
            o = torch.as_tensor(obs[:5])
            assert torch.allclose(model.policy.actor(o), model.policy.actor_target(o))


def test_checkpoint_selection_uses_validation_seeds_only(tmp_path):
    sys.path.insert(0, str(ROOT / "tools"))
    import select_checkpoint

    run = _train(tmp_path, "ppo", "--config", str(_small_ppo(tmp_path)), steps=256)  # checkpoints every 128 steps
    with pytest.raises(SystemExit, match="is the test family"):
        select_checkpoint.select(run, 1, family=0)  # the run's seed 0 is its test family
    summary = select_checkpoint.select(run, 1, family=9, progress=False)
    assert len(summary["candidates"]) >= 3  # two checkpoints and the final model
    assert summary["selected"]["total"] == max(c["total"] for c in summary["candidates"])
    assert (run / "selected" / "model.zip").is_file() and (run / "selected" / "config.yaml").is_file()
    result = json.loads((run / "selection" / f"step{summary['selected']['steps']}" / "eval.json").read_text())
    assert all(r["seed"] >= eval_seed(9, 0) for r in result["episode_records"])  # validation family 9, not the test seeds
    assert evaluate.main([str(run / "selected"), "--episodes", "1", "--label", "ppo (selected)", "--no-progress"]) == 0
    assert json.loads((run / "selected" / "eval" / "tiny-sumo" / "eval.json").read_text())["label"] == "ppo (selected)"


def _small_ppo(tmp_path):
    path = tmp_path / "small.yml"
    path.write_text("hyperparams: {n_steps: 128}\n")
    return path


@pytest.mark.slow
def test_transfer_table_and_cross_simulator_matrix(tmp_path):
    sys.path.insert(0, str(ROOT / "tools"))
    import transfer

    run = tmp_path / "rb"
    assert train.main(["--algo", "ppo", "--scenario", "roundabout", "--total-timesteps", "64", "--out", str(run),
                       "--config", str(_small_ppo(tmp_path)), "--no-progress"]) == 0  # fmt: skip
    out = tmp_path / "transfer"
    assert transfer.main([str(run), "--episodes", "1", "--no-baseline", "--out", str(out)]) == 0
    text = (out / "transfer.md").read_text()
    assert text.count("| PPO (SUMO-trained) |") == 6 + 1  # six scenario x simulator rows, one matrix row
    for scenario in ("roundabout", "highway", "merge"):
        assert f"| {scenario} | SUMO |" in text and f"| {scenario} | highway-env |" in text
    assert (out / "transfer.png").is_file() and (out / "distributions.png").is_file()
    cells = json.loads((out / "transfer.json").read_text())["PPO (SUMO-trained)"]
    assert set(cells) == {f"{s}/{b}" for s in ("roundabout", "highway", "merge") for b in ("sumo", "highway")}
    assert all("driving" in cell for cell in cells.values())
    assert transfer.main([str(tmp_path / "nowhere")]) == 2


def _failing_pendulum():
    import gymnasium as gym

    def boom(action):
        raise ValueError("boom in step")

    return gym.wrappers.TransformAction(gym.make("Pendulum-v1"), boom, gym.make("Pendulum-v1").action_space)


def test_hybrid_vec_env_reports_a_worker_error_in_the_training_process():
    import gymnasium as gym
    import numpy as np

    from agents.vecenv import HybridVecEnv

    venv = HybridVecEnv([lambda: gym.make("Pendulum-v1"), _failing_pendulum], pin=False)
    try:
        venv.reset()
        with pytest.raises(RuntimeError, match="boom in step"):
            venv.step(np.zeros((2, 1), dtype=np.float32))
    finally:
        venv.close()


def _pendulum():
    import gymnasium as gym

    return gym.make("Pendulum-v1")


def _ppo_rollout(cls, venv, n_steps, rollouts=1, learning_rate=3e-4):
    """(last buffer's arrays, episode returns) of PPO's first ``rollouts`` rollouts of ``n_steps``
    per env on ``venv``; a near-zero action std makes the policy's choices all but deterministic,
    so two ways of collecting compare."""
    from stable_baselines3.common.vec_env import VecMonitor

    venv.seed(3)
    model = cls("MlpPolicy", VecMonitor(venv), n_steps=n_steps, batch_size=100, n_epochs=1, seed=0, device="cpu",
                learning_rate=learning_rate, policy_kwargs={"net_arch": [64, 64], "log_std_init": -20.0})  # fmt: skip
    try:
        model.learn(rollouts * n_steps * venv.num_envs)
    finally:
        venv.close()
    buffer = model.rollout_buffer
    arrays = {key: getattr(buffer, key).copy() for key in ("observations", "actions", "rewards", "episode_starts", "values",
                                                             "returns", "advantages", "log_probs")}  # fmt: skip
    return arrays, [info["r"] for info in model.ep_info_buffer]


def test_parallel_rollouts_fill_the_buffer_as_sb3s_lock_step_collection_does():
    import numpy as np
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    from agents.vecenv import HybridVecEnv, with_parallel_rollouts

    # three rollouts of 150 steps per env: Pendulum's 200-step limit truncates in the second
    # (value bootstrap, auto-reset); learning rate 0 keeps the policy, so the sampled actions'
    # log-probabilities (which differ with the noise drawn) cannot steer the two apart
    hybrid = HybridVecEnv([_pendulum, _pendulum], pin=False)
    parallel, parallel_returns = _ppo_rollout(with_parallel_rollouts(PPO), hybrid, 150, rollouts=3, learning_rate=0.0)
    lock_step, lock_step_returns = _ppo_rollout(PPO, DummyVecEnv([_pendulum, _pendulum]), 150, rollouts=3, learning_rate=0.0)
    for key in ("observations", "actions", "rewards", "episode_starts", "values", "returns", "advantages"):
        np.testing.assert_allclose(parallel[key], lock_step[key], rtol=1e-4, atol=1e-4, err_msg=key)
    np.testing.assert_allclose(parallel_returns, lock_step_returns, rtol=1e-5)
    assert len(parallel_returns) == 4 and parallel["episode_starts"][100].tolist() == [1.0, 1.0]  # step 400 of 450


def test_parallel_rollouts_are_reproducible_across_updates():
    import numpy as np
    from stable_baselines3 import PPO

    from agents.vecenv import HybridVecEnv, with_parallel_rollouts

    cls = with_parallel_rollouts(PPO)
    # three rollouts of 150 steps: an episode spans rollouts, the workers keep their state between them
    first, first_returns = _ppo_rollout(cls, HybridVecEnv([_pendulum, _pendulum], pin=False), 150, rollouts=3)
    second, second_returns = _ppo_rollout(cls, HybridVecEnv([_pendulum, _pendulum], pin=False), 150, rollouts=3)
    for key, value in first.items():
        np.testing.assert_array_equal(value, second[key], err_msg=key)
    assert first_returns == second_returns


def test_parallel_rollouts_report_a_worker_error():
    from stable_baselines3 import PPO

    from agents.vecenv import HybridVecEnv, with_parallel_rollouts

    venv = HybridVecEnv([_pendulum, _failing_pendulum], pin=False)
    model = with_parallel_rollouts(PPO)("MlpPolicy", venv, n_steps=64, batch_size=64, seed=0, device="cpu")
    try:
        with pytest.raises(RuntimeError, match="boom in step"):
            model.learn(128)
    finally:
        venv.close()


def _dying_pendulum():
    import gymnasium as gym

    def die(action):
        os._exit(3)

    return gym.wrappers.TransformAction(gym.make("Pendulum-v1"), die, gym.make("Pendulum-v1").action_space)


def test_parallel_rollouts_report_a_worker_that_died():
    from stable_baselines3 import PPO

    from agents.vecenv import HybridVecEnv, with_parallel_rollouts

    venv = HybridVecEnv([_pendulum, _dying_pendulum], pin=False)
    model = with_parallel_rollouts(PPO)("MlpPolicy", venv, n_steps=64, batch_size=64, seed=0, device="cpu")
    try:
        with pytest.raises(RuntimeError, match=r"worker \d+ died \(exit code 3\)"):
            model.learn(128)
    finally:
        venv.close()
