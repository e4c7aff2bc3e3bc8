# scratch-lagrangian-following-target-ahead-margin.yml with the comfort term ten times heavier (0.1 -> 1.0 a step).
# With the throttle as a target speed, a change of the policy's output moves the commanded acceleration 2.3-4.6
# times as much as in the acceleration mode (a 0.1 change of the target is 0.7 m/s on a 13.9 m/s lane, tracked
# within 0.5 s; measured: 2.7), and eq. 8 reads the commanded acceleration: the target-ahead drivers' deterministic outputs moved
# 0.19 a step and tested at comfort 0.86 (map-limit 0.94), while at 0.1 a step the whole jitter cost them about
# 0.5 of reward an episode against the progress shaping's 20 (docs/lab-notes.md, section 25).
# Tried 2026-12-22 (seeds 0-1, 400k steps): seed 0 lengthened its episodes (152 steps, 56% training success at the
# end), seed 1 drove at 6.5 m/s with BA's comfort (0.858), DS 0.8115. Not kept.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
    action_mean_init: [0.5, 0.0]
env:
  observation: following
  steering_mode: offset
  throttle_mode: target-ahead
  reward:
    collision: -100.0
    progress: 20.0
    comfort: 1.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
  yield_gap: 3.0
