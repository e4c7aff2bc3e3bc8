# scratch-lagrangian-following.yml with the exploration narrowed on the steering only (std exp(-3.0) = 0.05 on the
# lateral command, the throttle's exp(-1.0) = 0.37 kept). On a one-lane roundabout the best lateral command is to
# hold the lane's centre; from scratch the policy learned an off-centre line (lane-centering 0.87-0.92) and a
# steering that changes from step to step (the comfort term counts it), both of them noise the wide initial std
# put into a dimension whose reward gradient is small (docs/lab-notes.md, section 20).
# Tried 2026-12-20 (3 seeds): comfort 0.941, lane-centering 0.929, DS 0.8504 against the recipe's 0.8518.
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
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
