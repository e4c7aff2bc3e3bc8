# scratch-lagrangian-following-target-speed.yml with the target speed's exploration narrowed (std exp(-2.0) =
# 0.14 of half the limit, about +-1 m/s on a 13.9 m/s lane): with the acceleration recipe's std of 0.37 a target
# drawn afresh every step asks for up to +-5 m/s^2 (tracked within 0.5 s), and that recipe's drivers approached
# at 60% of the limit and rode less comfortably than the acceleration's (docs/lab-notes.md, section 24).
# Tried 2026-12-22 (seed 0, 400k): slower still (efficiency 0.539), DS 0.7891.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-2.0, -3.0]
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
