# scratch-lagrangian-following-target-steer-margin-capped-fastlam.yml with the multiplier's step doubled again (0.2 ->
# 0.4 per rollout) and its bound raised (3 -> 6). With 0.2 and 3, PPO's multiplier reaches the bound at 400-500k steps
# while its training cost stays at 0.03-0.06 events an episode, three times the 0.01 budget, and the three seeds
# commit 18.7 safety events per 1,000 test crossings, where map-limit commits 8.0 (docs/lab-notes.md, section 26).
# A bound the budget can push past, reached sooner, prices the remaining events more.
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
