# scratch-lagrangian-following-target-ahead-margin.yml with the target speed tracked with a 1 s time constant
# (env.target_speed_time; 0.5 s by default). With the throttle as a target speed, a change of the policy's output
# moves the commanded acceleration 2.3-4.6 times as much as in the acceleration mode at 0.5 s (a 0.1 change of the
# target is 0.7 m/s on a 13.9 m/s lane; measured: 2.7), and eq. 8 reads the commanded acceleration: the
# target-ahead drivers' deterministic outputs moved 0.17-0.19 a step, as the acceleration drivers' do, and tested at
# comfort 0.86 against 0.94-0.95; a comfort term ten times heavier did not change it (docs/lab-notes.md,
# section 25). At 1 s the same output moves the acceleration half as much; a far target still gets the full
# acceleration and the full brake, and the speed lags a braking target by about 2 m/s (2 m/s^2 x 1 s).
# Tried 2026-12-22 (seeds 0-1, 400k steps): comfort 0.907-0.913; seed 0 slower (efficiency 0.628), seed 1 took
# tighter gaps (15 violations in 500 episodes); DS 0.8267 [0.8074, 0.8410]. Not kept.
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
  target_speed_time: 1.0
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
