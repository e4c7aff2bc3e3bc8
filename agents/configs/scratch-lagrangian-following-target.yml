# scratch-lagrangian-following.yml with the steering as a target offset from the lane centre (env.steering_mode:
# offset) in place of a lateral speed. With a lateral speed the deterministic policy's small bias is integrated
# into an offset (0.43 m off the centre on the recipe's seed 0, lane-centering 0.87-0.95 over seeds), and eq. 1's
# quadratic gives too little gradient near the centre to learn the correction; as a target, a bias of 0.02 is an
# offset of 0.07 m, and exploration moves the car inside its lane instead of drifting it (docs/lab-notes.md,
# section 21).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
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
