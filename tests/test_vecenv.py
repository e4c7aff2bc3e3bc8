"""HybridVecEnv and parallel rollouts: SubprocVecEnv's contract, SB3's buffer, reproducibility, worker failures."""

import os

import numpy as np
import pytest
from helpers import dying_pendulum, failing_pendulum, pendulum

from agents.envs import env_factory, make_env
from agents.vecenv import HybridVecEnv, with_parallel_rollouts


def test_hybrid_vec_env_matches_single_envs_and_restores_cpu_affinity():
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


def test_hybrid_vec_env_reports_a_worker_error_in_the_training_process():
    venv = HybridVecEnv([pendulum, failing_pendulum], pin=False)
    try:
        venv.reset()
        with pytest.raises(RuntimeError, match="boom in step"):
            venv.step(np.zeros((2, 1), dtype=np.float32))
    finally:
        venv.close()


def _ppo_rollout(cls, venv, n_steps, rollouts=1, learning_rate=3e-4):
    """(last buffer's arrays, episode returns) of PPO's first ``rollouts`` rollouts of ``n_steps``
    per env on ``venv``; a near-zero action std makes the policy's choices all but deterministic,
    so two ways of collecting compare."""
    from stable_baselines3.common.vec_env import VecMonitor

    venv.seed(3)
    model = cls(
        "MlpPolicy",
        VecMonitor(venv),
        n_steps=n_steps,
        batch_size=100,
        n_epochs=1,
        seed=0,
        device="cpu",
        learning_rate=learning_rate,
        policy_kwargs={"net_arch": [64, 64], "log_std_init": -20.0},
    )
    try:
        model.learn(rollouts * n_steps * venv.num_envs)
    finally:
        venv.close()
    buffer = model.rollout_buffer
    arrays = {
        key: getattr(buffer, key).copy()
        for key in ("observations", "actions", "rewards", "episode_starts", "values", "returns", "advantages", "log_probs")
    }
    return arrays, [info["r"] for info in model.ep_info_buffer]


def test_parallel_rollouts_fill_the_buffer_as_sb3s_lock_step_collection_does():
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    # three rollouts of 150 steps per env: Pendulum's 200-step limit truncates in the second
    # (value bootstrap, auto-reset); learning rate 0 keeps the policy, so the sampled actions'
    # log-probabilities (which differ with the noise drawn) cannot steer the two apart
    hybrid = HybridVecEnv([pendulum, pendulum], pin=False)
    parallel, parallel_returns = _ppo_rollout(with_parallel_rollouts(PPO), hybrid, 150, rollouts=3, learning_rate=0.0)
    lock_step, lock_step_returns = _ppo_rollout(PPO, DummyVecEnv([pendulum, pendulum]), 150, rollouts=3, learning_rate=0.0)
    for key in ("observations", "actions", "rewards", "episode_starts", "values", "returns", "advantages"):
        np.testing.assert_allclose(parallel[key], lock_step[key], rtol=1e-4, atol=1e-4, err_msg=key)
    np.testing.assert_allclose(parallel_returns, lock_step_returns, rtol=1e-5)
    assert len(parallel_returns) == 4 and parallel["episode_starts"][100].tolist() == [1.0, 1.0]  # step 400 of 450


def test_parallel_rollouts_are_reproducible_across_updates():
    from stable_baselines3 import PPO

    cls = with_parallel_rollouts(PPO)
    # three rollouts of 150 steps: an episode spans rollouts, the workers keep their state between them
    first, first_returns = _ppo_rollout(cls, HybridVecEnv([pendulum, pendulum], pin=False), 150, rollouts=3)
    second, second_returns = _ppo_rollout(cls, HybridVecEnv([pendulum, pendulum], pin=False), 150, rollouts=3)
    for key, value in first.items():
        np.testing.assert_array_equal(value, second[key], err_msg=key)
    assert first_returns == second_returns


def test_parallel_rollouts_report_a_worker_error():
    from stable_baselines3 import PPO

    venv = HybridVecEnv([pendulum, failing_pendulum], pin=False)
    model = with_parallel_rollouts(PPO)("MlpPolicy", venv, n_steps=64, batch_size=64, seed=0, device="cpu")
    try:
        with pytest.raises(RuntimeError, match="boom in step"):
            model.learn(128)
    finally:
        venv.close()


def test_parallel_rollouts_report_a_worker_that_died():
    from stable_baselines3 import PPO

    venv = HybridVecEnv([pendulum, dying_pendulum], pin=False)
    model = with_parallel_rollouts(PPO)("MlpPolicy", venv, n_steps=64, batch_size=64, seed=0, device="cpu")
    try:
        with pytest.raises(RuntimeError, match=r"worker \d+ died \(exit code 3\)"):
            model.learn(128)
    finally:
        venv.close()


@pytest.mark.parametrize("activation", ["tanh", "relu"])
def test_the_numpy_policy_gives_sb3s_values_and_log_probabilities_for_the_actions_it_samples(activation):
    """FastPolicy's (action, value, log-probability) against SB3's evaluate_actions on the same observations and the
    same actions: a wrong log-probability would bias every PPO update silently."""
    import gymnasium as gym
    import torch as th
    from stable_baselines3 import PPO

    from agents.vecenv import FastPolicy

    env = gym.make("Pendulum-v1")
    env.observation_space = gym.spaces.Box(-1.0, 1.0, (9, 7), np.float32)
    env.action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
    kwargs = {"net_arch": [32, 16], "log_std_init": -0.7, "activation_fn": {"tanh": th.nn.Tanh, "relu": th.nn.ReLU}[activation]}
    model = PPO("MlpPolicy", env, device="cpu", seed=0, policy_kwargs=kwargs)
    with th.no_grad():  # a log_std per action unlike the other, so a swapped or summed one would show
        model.policy.log_std.copy_(th.tensor([-0.3, -1.2]))
    assert FastPolicy.supports(model.policy)
    fast = FastPolicy(model.policy, seed=1)
    obs = np.random.default_rng(0).uniform(-1, 1, (64, 9, 7)).astype(np.float32)
    actions, values, log_probs = zip(*(fast(o) for o in obs), strict=True)
    with th.no_grad():
        sb3_values, sb3_log_probs, _entropy = model.policy.evaluate_actions(th.as_tensor(obs), th.as_tensor(np.stack(actions)))
        means = model.policy.get_distribution(th.as_tensor(obs)).distribution.mean.numpy()
    np.testing.assert_allclose(values, sb3_values.numpy().ravel(), rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(log_probs, sb3_log_probs.numpy(), rtol=1e-5, atol=1e-4)
    noise = (np.stack(actions) - means) / np.exp([-0.3, -1.2])
    assert abs(noise.mean()) < 0.3 and 0.7 < noise.std() < 1.3  # the actions are the mean plus the policy's noise
