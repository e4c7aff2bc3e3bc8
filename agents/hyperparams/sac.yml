# SAC (stable-baselines3), the named extra row beside DDPG. Keys under "default" apply everywhere; a scenario's
# section overrides them. SB3's defaults but for the network (the project's [64, 64]), the replay buffer and the
# warm-up, which follow hyperparams/ddpg.yml.
default:
  policy: MlpPolicy
  learning_rate: 3.0e-4
  buffer_size: 200000
  learning_starts: 1000
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  policy_kwargs:
    net_arch: [64, 64]
tiny:
  learning_starts: 200
