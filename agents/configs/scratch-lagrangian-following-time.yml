# scratch-lagrangian-following.yml (the from-scratch recipe) with idling priced at -1.2 a step (the env default's
# -0.8). Profiled by route share, the from-scratch drivers are slow on the approach arm (7-10 m/s on 13.9 m/s
# lanes); there the progress shaping's own time price (20 (1 - gamma) p a step) is near 0 and the step
# rewards of a clear road outweigh the offset, so lingering early pays. With the faster multiplier (the -offset12
# config) -1.2 raised the efficiency from 0.654 to 0.698 (docs/lab-notes.md, section 20).
# Tried 2026-12-20 (2 seeds): no faster (efficiency 0.685), more events, DS 0.8251 against the recipe's 0.8518.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
env:
  observation: following
  reward:
    offset: -1.2
    collision: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
