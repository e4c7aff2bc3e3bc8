"""The tools researchers already use: SB3's EvalCallback in-process, Gymnasium vector envs and RecordVideo,
rl-baselines3-zoo, and the plain-SB3 example script."""

import importlib.util
import subprocess
import sys
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import sumo_env

ROOT = Path(__file__).resolve().parents[1]


def test_sb3_eval_callback_with_an_eval_env_in_the_training_process(tmp_path):
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import EvalCallback

    train_env = gym.make(sumo_env.ENV_ID, scenario="tiny")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        eval_env = gym.make(sumo_env.ENV_ID, scenario="tiny")
        model = PPO("MlpPolicy", train_env, n_steps=128, batch_size=64, seed=0, device="cpu")
        callback = EvalCallback(eval_env, eval_freq=128, n_eval_episodes=1, best_model_save_path=str(tmp_path))
        model.learn(256, callback=callback)
    try:
        assert (tmp_path / "best_model.zip").is_file() and callback.last_mean_reward > -np.inf
        assert eval_env.unwrapped.backend.interface == "traci" and train_env.unwrapped.backend.interface == "libsumo"
        assert sum("runs SUMO through traci" in str(w.message) for w in caught) == 1  # one warning, saying why
    finally:
        eval_env.close()
        train_env.close()


def test_gymnasium_async_vector_env_with_spawned_workers():
    envs = gym.make_vec(
        sumo_env.ENV_ID, num_envs=2, vectorization_mode="async", vector_kwargs={"context": "spawn"}, scenario="tiny"
    )
    try:
        obs, _ = envs.reset(seed=3)
        obs, rewards, terminated, truncated, infos = envs.step(np.zeros((2, 2), dtype=np.float32))
        assert obs.shape == (2, 9, 7) and rewards.shape == (2,)
    finally:
        envs.close()


def test_gymnasium_record_video_with_the_rgb_array_frames(tmp_path):
    pytest.importorskip("moviepy", reason="RecordVideo needs moviepy: pip install -e '.[video]' in a checkout")
    env = gym.wrappers.RecordVideo(
        gym.make(sumo_env.ENV_ID, scenario="tiny", render_mode="rgb_array", render_size=128),
        str(tmp_path),
        episode_trigger=lambda k: True,
    )
    try:
        env.reset(seed=0)
        for _ in range(5):
            env.step(np.zeros(2, dtype=np.float32))
    finally:
        env.close()
    assert list(tmp_path.glob("*.mp4"))


@pytest.mark.slow
def test_rl_zoo_trains_with_evaluation_on_and_two_envs_then_replays(tmp_path):
    if importlib.util.find_spec("rl_zoo3") is None:
        pytest.skip("rl-baselines3-zoo is not installed: pip install -e '.[zoo]' in a checkout (docs/integrations.md)")
    common = ["--algo", "ppo", "--env", "sumo_env/Roundabout-v0", "--gym-packages", "sumo_env", "-f", str(tmp_path / "logs")]
    train = [
        sys.executable,
        "-m",
        "rl_zoo3.train",
        *common,
        "--conf-file",
        str(ROOT / "agents/hyperparams/zoo/ppo.yml"),
        "--n-timesteps",
        "2048",
        "--eval-freq",
        "1024",
        "--eval-episodes",
        "1",
    ]
    proc = subprocess.run(train, cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-2000:]
    enjoy = [sys.executable, "-m", "rl_zoo3.enjoy", *common, "--n-timesteps", "100", "--no-render"]
    proc = subprocess.run(enjoy, cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0 and "Episode" in proc.stdout, proc.stderr[-2000:]


@pytest.mark.slow
def test_the_plain_sb3_example_script_runs(tmp_path):
    proc = subprocess.run(
        [
            sys.executable,
            str(ROOT / "examples" / "train_sb3.py"),
            "--steps",
            "1024",
            "--scenario",
            "tiny",
            "--test-episodes",
            "1",
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "1 test episodes: success" in proc.stdout
