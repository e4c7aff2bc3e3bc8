# scratch-lagrangian-following-gap-target-steer-margin-capped-fastlam-anneal-floor.yml with the floor's multiplier
# stepping a quarter as fast (`success_lr` 0.25): an untrained driver arrives 0.1-0.3 short of the 0.9 floor for its
# first 50k steps, and at step 1.0 the floor paid its arrivals up to 1.1 x 100 on seeds that drive without it, which
# scored lower for it; a standstill is 0.9 short, and still raises the multiplier by 0.22 a rollout
# (docs/lab-notes.md, section 31).
# Tried 2026-12-24 (PPO, 800k, seeds 0 and 4): both drive; families 0-4: 0.8817 and 0.8923 (pooled 0.8870 [0.8751,
# 0.8983], 11.0 safety events per 1,000 crossings, seed 4 the one that stands without a floor); fresh family 16:
# 0.8706 and 0.8588 (map-limit 0.8595). Seeds 1-3 (a later session): all drive; five seeds 0.8860 [0.8782, 0.8934],
# 10.4 safety events per 1,000 crossings; fresh family 18: 0.8753 (map-limit 0.8617) (docs/lab-notes.md, section 32).
hyperparams:
  learning_rate: 3.0e-4
  learning_rate_final: 3.0e-5
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
    action_mean_init: [0.15, 0.0]
env:
  observation: following-gap
  steering_mode: offset
  throttle_mode: acceleration-capped
  reward:
    collision: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.2
  cost_scale: 100.0
  max_multiplier: 3.0
  yield_gap: 3.0
  min_success: 0.9
  success_lr: 0.25
  max_success_multiplier: 3.0
