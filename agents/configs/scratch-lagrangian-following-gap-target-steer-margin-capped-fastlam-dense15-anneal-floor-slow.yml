# scratch-lagrangian-following-gap-target-steer-margin-capped-fastlam-dense15-anneal.yml (trained at 1.5 times the
# scenario's demand, the learning rate annealed; its seed 0 stood from 50k steps) with the floor on success of
# -anneal-floor-slow.yml (`min_success` 0.9, `success_lr` 0.25): the recipe for drivers that must leave their
# roundabout, with the standstill priced (docs/lab-notes.md, sections 29-32).
# Tried 2026-12-24 (PPO, 800k, seed 0, 3,103 s): the floor paid up to 2.8 x 100 an arrival over the first 100k steps
# and fell to 0 by 471k; the seed drove (training success >= 0.92 from 176k). Families 0-4: 0.8843 [0.8756, 0.8921],
# 8.0 safety events per 1,000 crossings (map-limit 8.0); fresh family 18: 0.8800; fivearm 96% and 98%, roundabout2
# 97% and 100%, netedit 98% and 100% (families 0 and 14). Seed 1 (2,564 s): fivearm 98% and 97%, roundabout2 and
# netedit 100% on both families; families 0-4 0.8758 a family on average, 3 at-fault collisions and 6 violations.
# Seed 2 (2026-12-25, 6,435 s): fivearm 100% and 96%, roundabout2 99% and 100%, netedit 100% and 96%; families 0-4
# 0.8588 with 10 at-fault collisions (docs/lab-notes.md, section 33).
hyperparams:
  learning_rate: 3.0e-4
  learning_rate_final: 3.0e-5
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
    action_mean_init: [0.15, 0.0]
env:
  demand_scale: 1.5
  observation: following-gap
  steering_mode: offset
  throttle_mode: acceleration-capped
  reward:
    collision: -100.0
    progress: 20.0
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
