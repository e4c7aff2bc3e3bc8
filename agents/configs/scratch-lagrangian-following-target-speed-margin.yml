# scratch-lagrangian-following-target-speed.yml (the throttle as a target speed: -1 stands, +1 drives at the
# lane's limit) with the 3 s margin of scratch-lagrangian-following-target-steer-margin.yml in the constraint (an
# entry under 3 s from a priority vehicle costs an event): the margin cut the events and cost pace
# (docs/lab-notes.md, section 23); the target speed is meant to give the pace back.
# Tried 2026-12-22 (seed 0, 400k): no violation in 500 test episodes, but slow (efficiency 0.604), DS 0.8271.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
env:
  observation: following
  steering_mode: offset
  throttle_mode: target
  reward:
    collision: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
  yield_gap: 3.0
