# scratch-lagrangian-conflict.yml on the following observation: the conflict observation plus a row with the frame's
# TTC (the backend's leader along the ego's lanes and its junction foes, in sensing range) and its urgency. The
# conflict observation's only TTC is a straight-corridor test that is blind on the ring: replayed, 5 of the 8
# at-fault collisions of a from-scratch model on test family 0 closed from TTC 3 s to 0 while the observation read
# "nothing ahead" (docs/lab-notes.md, section 18).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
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
