# scratch-lagrangian-following-gap-target-steer-margin-capped-fastlam-anneal.yml with a floor on success
# (`lagrangian.min_success`, 0.9): a second constraint whose multiplier pays an arrival while fewer than 90% of a
# rollout's training episodes reach the exit, and falls back to 0 once more do. The cost constraint alone has an
# equilibrium at a standstill (no entry, no event, and a multiplier that falls by 0.002 a rollout from near its
# bound): seed 4 of the annealed recipe stopped driving by 100k steps and never drove again (docs/lab-notes.md,
# section 31).
# Tried 2026-12-24 (PPO, 800k, seeds 0, 1, 4): seed 4 drives (families 0-4: 0.8873, 3 at-fault collisions and 3
# violations in 500 episodes); seeds 0 and 1 score below their runs without the floor (0.8763 against 0.8914, 0.8754
# against 0.8815), which it paid early on (its multiplier up to 1.1); pooled 0.8797 [0.8703, 0.8887], 12.0 safety
# events per 1,000 crossings; fresh family 16: 0.8806 against map-limit's 0.8595.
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
  success_lr: 1.0
  max_success_multiplier: 3.0
