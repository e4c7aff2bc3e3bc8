# scratch-lagrangian-following-highway-target.yml with the policy's mean action starting at a throttle of 0.15
# (policy_kwargs.action_mean_init) instead of 0. Braking is twice as strong as accelerating (6 against 3 m/s^2), so a
# zero-mean throttle brakes on average: on the highway backend an untrained policy with std 0.22 timed out standing
# in 12 of 12 episodes, and the target-offset run learned to stand still by 35k steps. With the mean at 0.15 the same
# noise arrives in 5 of 12 and collides in 7 (docs/lab-notes.md, section 21).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.5
    action_mean_init: [0.15, 0.0]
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
