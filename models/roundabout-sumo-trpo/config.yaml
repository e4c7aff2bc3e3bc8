algo: trpo
backend: sumo
scenario: roundabout
seed: 0
total_timesteps: 400000
n_envs: 1
vec_env: hybrid
checkpoint_freq: 50000
eval_freq: 0
eval_episodes: 30
hyperparams:
  policy: MlpPolicy
  learning_rate: 0.001
  n_steps: 4096
  batch_size: 256
  gamma: 0.99
  gae_lambda: 0.95
  target_kl: 0.01
  policy_kwargs:
    net_arch:
    - 64
    - 64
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
  log_std: -2.5
  dagger_rounds: 4
  anchor_steps: 20
  anchor_weight: 1.0
safety_layer: true
safety_penalty: 0.0
objective: driving-score
versions:
  python: 3.11.7
  sumo_env: 0.1.0
  gymnasium: 1.4.0
  stable_baselines3: 2.9.2
  sb3_contrib: 2.9.2
  torch: 2.13.0+cpu
