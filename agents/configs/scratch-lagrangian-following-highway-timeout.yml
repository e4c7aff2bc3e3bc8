# scratch-lagrangian-following-highway-prior.yml with a price on running out of time (reward.timeout, -100, as a
# collision). With the mean throttle at 0.15 the highway run drove at first (up to 77% training success at 20k
# steps, with at-fault events in 28-37% of the episodes) and then learned to stand still by 30k: a collision costs
# 100 (plus the multiplier's price) and a standing episode about 28, so at that event rate standing was the better
# bet. Priced at 100 more, standing loses to driving while fewer than 2/3 of the episodes end in an at-fault event
# (1/3 at the multiplier's cap of 3) (docs/lab-notes.md, section 21).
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
