# scratch-lagrangian-following-target-steer.yml with a fixed price per right-of-way violation (reward.right_of_way,
# -50) on top of the Lagrangian's learned price per safety event. Its two seeds lost almost all their driving score
# to violations: 2 at-fault collisions and 24 violations in 1,000 test episodes, each violation zeroing its
# episode, while the episodes without an event scored as map-limit's do (0.879 against 0.877). On the
# extended observation the same -50 had cut violations 36 -> 22 and raised the efficiency (docs/lab-notes.md,
# sections 15 and 21).
# Tried 2026-12-21 (seeds 0 and 1): seed 0 stood still from the start (0% training success over 400k steps);
# seed 1: see docs/lab-notes.md, section 21.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
env:
  observation: following
  steering_mode: offset
  reward:
    collision: -100.0
    right_of_way: -50.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
