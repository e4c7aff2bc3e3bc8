"""Train PPO on the roundabout with plain stable-baselines3 and Gymnasium: no project CLI, nothing hidden.

    python examples/train_sb3.py --steps 100000

Two envs in worker processes (each its own libsumo), the shaped training reward of the
project's runs, an evaluation env in this process with SB3's EvalCallback, then a test on
seeds no training episode used, scored with the project's driving score.
"""

import argparse

import gymnasium as gym
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import SubprocVecEnv

import sumo_env  # registers sumo_env/Roundabout-v0
from agents import seeds
from agents.evaluate import run_episodes
from agents.metrics import headline

SHAPING = {"reward": {"offset": -0.8, "collision": -20.0, "arrive": 20.0}}  # agents/hyperparams/env.yml


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=100_000)
    p.add_argument("--scenario", default="roundabout")
    p.add_argument("--test-episodes", type=int, default=20)
    args = p.parse_args()
    kwargs = {"scenario": args.scenario, **SHAPING}
    train_env = make_vec_env(sumo_env.ENV_ID, n_envs=2, seed=0, env_kwargs=kwargs, vec_env_cls=SubprocVecEnv)
    eval_env = gym.make(sumo_env.ENV_ID, **kwargs)  # in this process: libsumo is free here (the workers have their own)
    callback = EvalCallback(eval_env, eval_freq=max(1, args.steps // 10), n_eval_episodes=5, best_model_save_path="runs/sb3")
    model = PPO("MlpPolicy", train_env, n_steps=1024, policy_kwargs={"net_arch": [64, 64]}, seed=0, device="cpu")
    model.learn(args.steps, callback=callback)
    train_env.close()

    # test family 0: the seeds evaluate uses for it, which no training or validation episode uses (agents/seeds.py),
    # driven by the loop evaluate itself runs
    records, _samples, _media = run_episodes(
        eval_env, model, lambda k: seeds.test_seed(0, k), args.test_episodes, deterministic=True, progress=True
    )
    eval_env.close()
    scores = headline(records)
    success = sum(r.success for r in records) / len(records)
    print(f"{args.test_episodes} test episodes: success {success:.0%}, driving score {scores['driving_score']:.3f}")


if __name__ == "__main__":
    main()
