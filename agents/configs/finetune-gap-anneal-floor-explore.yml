# finetune-gap-anneal-floor.yml (CA) with the throttle's exploration after cloning at the from-scratch recipe's
# (log std -1.0, std 0.37, where CA's -2.0 gives 0.14): asked whether CA kept its clone's entries 2-3 s ahead of a
# priority car (10 violations in 500 test episodes, CA's own 14) because too little exploration on the throttle
# reached the waits that the margin's cost asks for. Only that line differs from CA.
# Tried 2026-12-25 (PPO, seed 0, 8 tiled slots, 600k steps, 3,309 s with three other runs on the two cores):
# families 0-4: 0.8723 [0.8549, 0.8867], 99.4% success, 3 at-fault collisions and 7 violations, comfort 0.920 (CA
# 0.932): the wider exploration bought collisions, not waits. Not kept (docs/lab-notes.md, section 34).
hyperparams:
  learning_rate: 3.0e-4
  learning_rate_final: 3.0e-5
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
env:
  observation: following-gap
  steering_mode: offset
  throttle_mode: acceleration-capped
  reward:
    collision: -100.0
    progress: 20.0
pretrain:
  controller: map-limit
  steps: 20000
  epochs: 40
  dagger_rounds: 3
  log_std: -1.0
  steering_log_std: -3.0
  anchor_steps: 20
  anchor_weight: 1.0
  anchor_decay: 0.95
  actor_frozen_rollouts: 5
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.2
  cost_scale: 100.0
  max_multiplier: 3.0
  yield_gap: 3.0
  min_success: 0.9
  success_lr: 0.25
  max_success_multiplier: 3.0
