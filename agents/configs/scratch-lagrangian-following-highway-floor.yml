# scratch-lagrangian-following-highway-timeout.yml (TRPO's three seeds there: 89%, 94%, 74% success) with the floor
# on success of the SUMO recipe (`lagrangian.min_success` 0.9, `success_lr` 0.25): a multiplier that pays each
# arrival while fewer than 90% of a rollout's episodes arrive. Its runs there stood or crawled at times (the
# capped variant stood by 40k steps); the floor prices exactly that (docs/lab-notes.md, sections 21, 27, 31).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.5
    action_mean_init: [0.15, 0.0]
env:
  observation: following
  steering_mode: offset
  reward:
    collision: -100.0
    off_road: -100.0
    timeout: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
  min_success: 0.9
  success_lr: 0.25
  max_success_multiplier: 3.0
