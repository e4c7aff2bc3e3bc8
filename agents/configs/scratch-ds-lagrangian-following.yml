# Tried 2026-12-17 with TRPO (seeds 0, 1) and kept as an ablation: 45.0 safety events per 1,000 crossings against the
# shaped recipe's 15.0 on the same seeds, no faster (docs/lab-notes.md, section 18).
# scratch-ds-lagrangian-conflict.yml on the following observation: the driving-score objective (the reward values
# speed, headway, comfort and the infractions with the evaluation's own weights) under the Lagrangian, for the gap
# the following recipes leave to map-limit's driving score (slower driving, late give-way at the entry;
# docs/lab-notes.md, section 18). An event's price is scaled to the objective's return of about one per episode.
objective: driving-score
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
env:
  observation: following
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 1.0
  max_multiplier: 3.0
