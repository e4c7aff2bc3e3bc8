# scratch-lagrangian-following-target-steer.yml with the throttle as a target speed too (env.throttle_mode:
# target: -1 stands, +1 drives at the lane's limit, tracked as the scripted drivers track theirs). The recipe's
# drivers lose their driving score to pace: they approach the ring at 7-10 m/s on 13.9 m/s lanes where map-limit
# holds the limit until it brakes for the yield line (docs/lab-notes.md, sections 20 and 23). With an
# acceleration, holding the limit takes a policy that sends zero exactly once there and anything else drifts the
# speed; with a target, the limit is one constant action and exploration noise no longer integrates into speed.
# Tried 2026-12-22 (seed 0, 400k): slower and jerkier (efficiency 0.589, comfort 0.867), 11 violations in 500
# test episodes, DS 0.8025: the policy approaches at 60% of the limit. Not the recipe.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
env:
  observation: following
  steering_mode: offset
  throttle_mode: target
  reward:
    collision: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
