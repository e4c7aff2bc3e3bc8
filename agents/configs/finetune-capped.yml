# Fine-tuning from the clone, without the safety layer, in the from-scratch recipe's action modes: a DAgger clone of
# the honest map-limit driver with the steering as a target offset and the acceleration capped at the look-ahead
# speed (the scripted drivers send these modes: the lane's centre, and the acceleration they would send uncapped),
# then PPO-Lagrangian on scratch-lagrangian-following-target-steer-margin-capped-fastlam.yml's reward and constraint
# (the highest-scoring from-scratch recipe measured). The critic learns alone for the first 5 rollouts (PIRLNav), the
# cloning anchor decays by 0.95 a rollout (DAPG); the steering's exploration stays narrow (log std -3, the
# from-scratch recipe's), the throttle's starts at exp(-2) = 0.14 around the clone's.
# Tried 2026-12-22 (PPO, seed 0, 8 tiled slots, 600k steps): the clone 0.8625 [0.8473, 0.8751] (families 0-4); the
# fine-tune's training cost stayed at 0.05-0.13 events an episode, the multiplier at its bound from 300k, and it
# collapsed after 500k (final model: 78.6% success, DS 0.6672); its 300k checkpoint 0.8666, P(improvement) over the
# clone 0.506 [0.467, 0.546]: no gain (docs/lab-notes.md, section 27).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
env:
  observation: following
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
