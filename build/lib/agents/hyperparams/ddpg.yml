# DDPG (stable-baselines3). Keys under "default" apply everywhere; a scenario's section overrides them.
# action_noise_sigma: std of the Gaussian exploration noise (our key, turned into SB3's action_noise).
default:
  policy: MlpPolicy
  learning_rate: 1.0e-3
  buffer_size: 200000
  learning_starts: 1000
  batch_size: 128
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  action_noise_sigma: 0.2
  policy_kwargs:
    net_arch: [64, 64]
tiny:
  learning_starts: 200
