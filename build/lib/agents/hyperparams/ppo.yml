# PPO (stable-baselines3). Keys under "default" apply everywhere; a scenario's section overrides them.
# Actor and critic: two hidden layers of 64 (the paper's).
default:
  policy: MlpPolicy
  learning_rate: 3.0e-4
  n_steps: 1024
  batch_size: 64
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: [64, 64]
tiny:
  n_steps: 256
