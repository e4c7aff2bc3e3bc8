# Fine-tuning the clone in the best from-scratch recipe's setting: a DAgger clone of the honest map-limit driver on
# the leader's-gap observation, with the steering as a target offset and the acceleration capped at the look-ahead
# speed, then PPO-Lagrangian on scratch-lagrangian-following-gap-target-steer-margin-capped-fastlam-anneal-floor-slow.yml's
# reward and constraints: the 3 s margin, the learning rate annealed from 3e-4 to 3e-5 over the run, and the floor on
# success that prices the wait which made the margin's fine-tune from the clone collapse (finetune-capped.yml).
# The critic learns alone for the first 5 rollouts (PIRLNav), the cloning anchor decays by 0.95 a rollout (DAPG).
# Tried 2026-12-24 (PPO, seed 0, 8 tiled slots, 600k steps, 3,576 s with four other processes on the two cores): no
# collapse (training success 0.92-1.00 a rollout throughout; the floor never paid); families 0-4: 0.8794 [0.8637,
# 0.8930], 100% success, no collision, 14 violations, against its clone's 0.8689 [0.8530, 0.8815] with 10:
# P(improvement) over the clone 0.613 [0.574, 0.650], less safe by `compare`'s rule; fresh family 18: 0.8997
# against its clone's 0.8651 (docs/lab-notes.md, section 32).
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
  log_std: -2.0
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
