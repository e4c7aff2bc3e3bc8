# finetune-gap-anneal-floor.yml trained at 1.5 times the scenario's demand, as the from-scratch recipe for drivers
# that must leave their roundabout (scratch-...-dense15-anneal-floor-slow.yml): a DAgger clone of the honest map-limit
# driver on the leader's-gap observation (steering as a target offset, acceleration capped at the look-ahead speed),
# cloned in the denser traffic, then PPO-Lagrangian with the 3 s margin, the learning rate annealed from 3e-4 to 3e-5
# and the floor on success. The critic learns alone for the first 5 rollouts (PIRLNav), the cloning anchor decays by
# 0.95 a rollout (DAPG).
# Tried 2026-12-25 (PPO, seed 0, 8 tiled slots, 600k steps, 5,766 s with three other runs on the cores): families
# 0-4 0.8711 [0.8537, 0.8843], 3 at-fault collisions and 8 violations, against its clone's 0.8600 with 5:
# P(improvement) over the clone 0.608 [0.564, 0.651], less safe; below finetune-gap-anneal-floor.yml's 0.8794. Not
# kept (docs/lab-notes.md, section 33).
hyperparams:
  learning_rate: 3.0e-4
  learning_rate_final: 3.0e-5
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
env:
  demand_scale: 1.5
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
