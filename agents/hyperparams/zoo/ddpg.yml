# rl-baselines3-zoo hyperparameters for DDPG, as agents/hyperparams/ddpg.yml; see ppo.yml.
sumo_env/Roundabout-v0:
  n_timesteps: !!float 3e5
  policy: "MlpPolicy"
  learning_rate: !!float 1e-3
  buffer_size: 200000
  learning_starts: 1000
  batch_size: 128
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  noise_type: "normal"
  noise_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64])"
  env_wrapper:
    - agents.objective.DrivingScoreReward
