# scratch-lagrangian-following-steer-lam.yml with idling priced higher: offset -1.0 a step (the env default's -0.8).
# With -0.8 the step rewards of a clear road nearly cancel the offset, so arriving 10 steps sooner pays about +1 on a
# return of ~15 and the from-scratch drivers kept to efficiency 0.65-0.72, below SUMO's own driver's 0.77; the
# faster multiplier holds the safety events while the price of time rises (docs/lab-notes.md, section 20).
# Tried 2026-12-20 (seed 0): DS 0.8376.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
env:
  observation: following
  reward:
    offset: -1.0
    collision: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 1.0
  multiplier_lr: 0.5
  cost_scale: 100.0
  max_multiplier: 3.0
