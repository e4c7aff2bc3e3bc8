# scratch-lagrangian-following-highway.yml with the steering as a target offset from the lane centre (env.steering_mode:
# offset). On the highway-env backend a lateral-speed command's noise is integrated by the bicycle model into a
# drift off the road: every early episode ended off the road, and the policy learned to stand still (docs/lab-notes.md,
# section 19). As a target offset, steering noise of std 0.22 moves the car about 0.9 m inside its lane and no further
# (docs/lab-notes.md, section 21).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.5
env:
  observation: following
  steering_mode: offset
  reward:
    collision: -100.0
    off_road: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
