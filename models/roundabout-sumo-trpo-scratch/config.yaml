algo: trpo
backend: sumo
scenario: roundabout
seed: 2
total_timesteps: 800000
n_envs: 1
vec_env: hybrid
layout: tiled
egos: 8
checkpoint_freq: 20000
eval_freq: 0
eval_episodes: 30
hyperparams:
  policy: MlpPolicy
  learning_rate: 0.0003
  n_steps: 2048
  batch_size: 128
  gamma: 0.99
  gae_lambda: 0.95
  target_kl: 0.01
  policy_kwargs:
    net_arch:
    - 64
    - 64
    log_std_init:
    - -1.0
    - -3.0
    action_mean_init:
    - 0.15
    - 0.0
  learning_rate_final: 3.0e-05
env:
  reward:
    offset: -0.8
    collision: -100.0
    arrive: 20.0
    progress: 20.0
  observation: following-gap
  steering_mode: offset
  throttle_mode: acceleration-capped
safety_layer: false
safety_penalty: 0.0
objective: env
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.2
  cost_scale: 100.0
  max_multiplier: 3.0
  near_miss_cost: 0.0
  near_miss_ttc: 1.5
  yield_gap: 3.0
  multiplier_kp: 0.0
  multiplier_kd: 0.0
  pid_ema: 0.95
  pid_delay: 10
  min_success: 0.9
  success_lr: 0.25
  max_success_multiplier: 3.0
privileged: false
init_from: null
versions:
  python: 3.11.7
  sumo_env: 0.1.0
  gymnasium: 1.4.0
  stable_baselines3: 2.9.2
  sb3_contrib: 2.9.2
  torch: 2.13.0+cpu
