# scratch-lagrangian-following-steer-lam.yml with the throttle's exploration narrowed too (std exp(-1.6) = 0.20, from
# 0.37). With 0.37 the training policy's throttle noise is about +-1.8 m/s^2 a step: its training episodes kept
# 3-5% safety events whatever the multiplier, and a policy that must keep its margins against its own noise drives
# its deterministic test episodes slower than it needs to (docs/lab-notes.md, section 20).
# Tried 2026-12-20: seed 0 DS 0.8390 (the smoothest, the slowest), seed 1 never left the standstill.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.6, -3.0]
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
