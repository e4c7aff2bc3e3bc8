algo: ddpg
backend: sumo
scenario: roundabout
seed: 0
total_timesteps: 100000
n_envs: 1
vec_env: hybrid
checkpoint_freq: 10000
eval_freq: 0
eval_episodes: 30
hyperparams:
  policy: MlpPolicy
  learning_rate: 0.0001
  buffer_size: 200000
  learning_starts: 2000
  batch_size: 128
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  action_noise_sigma: 0.05
  policy_kwargs:
    net_arch:
    - 64
    - 64
    n_critics: 1
env:
  reward:
    offset: -0.8
    collision: -20.0
    arrive: 20.0
pretrain:
  controller: speed-limit
  steps: 20000
  epochs: 40
  batch_size: 256
  learning_rate: 0.001
  log_std: -1.5
  dagger_rounds: 4
  anchor_steps: 1
  anchor_weight: 1.0
safety_layer: true
objective: driving-score
versions:
  python: 3.11.7
  sumo_env: 0.1.0
  gymnasium: 1.4.0
  stable_baselines3: 2.9.2
  sb3_contrib: 2.9.2
  torch: 2.13.0+cpu
