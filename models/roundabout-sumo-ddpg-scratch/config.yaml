algo: ddpg
backend: sumo
scenario: roundabout
seed: 2
total_timesteps: 150000
n_envs: 1
vec_env: hybrid
layout: shared
egos: 1
checkpoint_freq: 20000
eval_freq: 0
eval_episodes: 30
hyperparams:
  policy: MlpPolicy
  learning_rate: 0.001
  buffer_size: 200000
  learning_starts: 1000
  batch_size: 128
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  action_noise_sigma: 0.2
  policy_kwargs:
    net_arch:
    - 64
    - 64
    n_critics: 1
env:
  reward:
    offset: -0.8
    collision: -100.0
    arrive: 20.0
    progress: 20.0
  observation: following
safety_layer: false
safety_penalty: 0.0
objective: env
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
  near_miss_cost: 0.0
  near_miss_ttc: 1.5
privileged: false
versions:
  python: 3.11.7
  sumo_env: 0.1.0
  gymnasium: 1.4.0
  stable_baselines3: 2.9.2
  sb3_contrib: 2.9.2
  torch: 2.13.0+cpu
