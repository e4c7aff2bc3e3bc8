# scratch-lagrangian-following-steer.yml with a multiplier that learns five times as fast and starts at 1. With the
# steer config's multiplier (init 0.5, lr 0.1) the training episodes kept 3-5% safety events against the 1% budget
# for 400k steps while the multiplier crept from 0.5 to 1.0, and the test episodes' events (12 right-of-way
# violations and 3 at-fault collisions in 500, each zeroing its episode) were most of what kept the driving score
# below the honest baseline's (docs/lab-notes.md, section 20).
# Tried 2026-12-20 (seed 0): no at-fault collision in 500 test episodes, slower, DS 0.8454.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
env:
  observation: following
  reward:
    collision: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 1.0
  multiplier_lr: 0.5
  cost_scale: 100.0
  max_multiplier: 3.0
