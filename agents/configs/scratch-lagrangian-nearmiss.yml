# scratch-lagrangian-conflict.yml with near misses in the Lagrangian's cost (agents.lagrangian): the step on which the
# moving ego comes under 1.5 s to collision (the driving score's TTC bound) costs half an event. The conflict
# observation's from-scratch runs gave way at the entry but rear-ended the car ahead on the ring (docs/lab-notes.md,
# section 16); a collision-only cost signals that in few episodes, a near miss in many more.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
env:
  observation: conflict
  reward:
    collision: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
  near_miss_cost: 0.5
  near_miss_ttc: 1.5
