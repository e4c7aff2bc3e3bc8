# Tried 2026-12-18 (seed 0) and kept as an ablation: DS 0.8532 against its warm start's 0.8624 (docs/lab-notes.md,
# section 19).
# finetune-lagrangian-following.yml on the driving-score objective: the clone of map-limit fine-tuned on a reward
# whose return is the episode's driving score (agents/objective.py), an event priced on top by the Lagrangian in
# the objective's units. On the shaped reward the fine-tune drifted away from what the score values (slower, less
# comfortable than its clone: docs/lab-notes.md, section 19); from scratch this objective gave way too seldom
# (section 18), which a clone that gives way need not learn. The critic, fitted to the env's reward by the warm
# start, learns the objective's return alone for the first 10 rollouts.
objective: driving-score
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
env:
  observation: following
pretrain:
  controller: map-limit
  steps: 20000
  epochs: 40
  dagger_rounds: 3
  log_std: -2.0
  anchor_steps: 20
  anchor_weight: 1.0
  anchor_decay: 0.95
  actor_frozen_rollouts: 10
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 1.0
  max_multiplier: 3.0
