# scratch-lagrangian-following-target-steer-margin-capped.yml with a 4 s margin in the constraint in place of 3 s.
# PPO on the capped recipe is the fastest learned driver measured (efficiency 0.738, map-limit 0.708) and the first
# whose episodes score above map-limit's (P(improvement) 0.592 [0.558, 0.628], 2 seeds), but it enters tighter
# gaps than TRPO (5th percentile 2.74-3.06 s, TRPO's 3.4-4.7 s) and commits 24 safety events per 1,000 crossings
# (map-limit 8): its training cost stays at 0.04-0.05 an episode, above the limit, close to the 3 s line. A wider
# margin prices the entries that come close to a violation (docs/lab-notes.md, section 26).
# Tried 2026-12-22 (PPO, seed 0, 400k): 4.0 [0.0, 12.0] events per 1,000 test crossings, no violation, gaps the
# widest of any PPO driver (5th percentile 4.74 s), and slower (efficiency 0.683): DS 0.8690. Not continued.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
    action_mean_init: [0.15, 0.0]
env:
  observation: following
  steering_mode: offset
  throttle_mode: acceleration-capped
  reward:
    collision: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
  yield_gap: 4.0
