# scratch-lagrangian-following-target-steer-margin-capped-fastlam.yml with the multiplier's step doubled again (0.2 ->
# 0.4 per rollout) and its bound raised (3 -> 6). With 0.2 and 3, PPO's multiplier reaches the bound at 400-500k steps
# while its training cost stays at 0.03-0.06 events an episode, three times the 0.01 budget, and the three seeds
# commit 18.7 safety events per 1,000 test crossings, where map-limit commits 8.0 (docs/lab-notes.md, section 26).
# A bound the budget can push past, reached sooner, prices the remaining events more.
# Tried 2026-12-22 (PPO, seeds 0-1, 800k): DS 0.8654 [0.8524, 0.8785], 15.0 [3.0, 31.0] safety events per 1,000
# crossings, efficiency 0.707: slower than the 0.2 step's 0.8808 and not shown safer; the multiplier reached 5 by
# 650k with the training cost still 0.02-0.04 (docs/lab-notes.md, section 27). Not kept.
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
  multiplier_lr: 0.4
  cost_scale: 100.0
  max_multiplier: 6.0
  yield_gap: 3.0
