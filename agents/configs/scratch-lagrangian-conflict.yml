# scratch-lagrangian.yml on the conflict observation: the extended observation plus a row on the ego's next give-way
# point (its distance, the nearest priority car's time to it, the ego's own time, the margin), the signal the
# from-scratch runs lacked to learn to wait for a gap (docs/lab-notes.md, section 16).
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
# A first try with multiplier_lr 2.0 and no tighter bound drove the multiplier to 16.8 within 140k steps and the policy
# to stand still (0% success, no events): a slower step and a bound of 3 (an event costing at most 300) instead.
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
