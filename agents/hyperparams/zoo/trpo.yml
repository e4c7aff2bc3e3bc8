# rl-baselines3-zoo hyperparameters for TRPO (sb3-contrib), as agents/hyperparams/trpo.yml; see ppo.yml.
sumo_env/Roundabout-v0:
  n_envs: 2
  n_timesteps: !!float 3e5
  policy: "MlpPolicy"
  n_steps: 1024
  batch_size: 128
  gamma: 0.99
  gae_lambda: 0.95
  target_kl: 0.01
  learning_rate: !!float 1e-3
  policy_kwargs: "dict(net_arch=[64, 64])"
  env_wrapper:
    - agents.objective.DrivingScoreReward
