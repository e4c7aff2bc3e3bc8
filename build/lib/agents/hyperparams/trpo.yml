# TRPO (sb3-contrib). Keys under "default" apply everywhere; a scenario's section overrides them.
default:
  policy: MlpPolicy
  learning_rate: 1.0e-3
  n_steps: 1024
  batch_size: 128
  gamma: 0.99
  gae_lambda: 0.95
  target_kl: 0.01
  policy_kwargs:
    net_arch: [64, 64]
tiny:
  n_steps: 256
