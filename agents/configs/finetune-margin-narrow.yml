# A fine-tune (train --init-from RUN) of a driver trained with the 3 s margin
# (scratch-lagrangian-following-target-steer-margin.yml), the same recipe with the throttle's exploration narrowed to
# std exp(-2.5) = 0.08 (policy_kwargs.init_from_log_std; the trained policies end near 0.19-0.24): the policy is
# tested deterministic but trained under noise of about +-1 m/s^2 a step, so it learns the caution that noise
# needs; near-deterministic rollouts let it learn the pace its own deterministic driving allows
# (docs/lab-notes.md, section 24).
# Tried 2026-12-22 (200k steps from AR seed 2 and from the rolling start's seed 1): no change at test (DS 0.8633
# and 0.8635 against their starts' 0.8674 and 0.8644).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
    init_from_log_std: [-2.5, -3.0]
env:
  observation: following
  steering_mode: offset
  reward:
    collision: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
  yield_gap: 3.0
