# scratch-lagrangian-following-target.yml with the steering's exploration narrowed (std exp(-3.0) = 0.05, the
# throttle's 0.37 kept). With the steering as a target offset, the deterministic policy's steering is the offset:
# the target try (std 0.37 on both) steered |0.19| on average, 0.42 m off the centre, pushed to the sublane
# model's 0.8 m limit (lane-centering 0.90-0.92); TRPO's KL bound moves a Gaussian's mean by at most about its std
# an update, so a narrow steering keeps the mean near the centre it starts at (docs/lab-notes.md, section 21).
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
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
