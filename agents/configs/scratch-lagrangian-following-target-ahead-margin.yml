# scratch-lagrangian-following-target-steer-margin-push.yml with the throttle as a target speed that looks ahead
# (env.throttle_mode: target-ahead: -1 stands, +1 drives at the speed the road allows, slowing at 2 m/s^2 ahead of
# a slower next lane, as the map-limit driver does). The learned drivers approach the ring at 7-10 m/s on 13.9 m/s
# lanes where map-limit holds 12-13 (docs/lab-notes.md, section 20); with the plain target speed (+1 = the lane's
# own limit) a policy at +1 brakes at 6 m/s^2 on the junction's first metre and learned to approach slower still
# (section 24). Here +1 is the limit driver's pace, and the rolling start is the mean target at 75% of it.
# Tried 2026-12-22 (seeds 0-2, 400k steps): the speeding gone (2% of steps over the limit, the shipped acceleration
# model's 20%), comfort 0.85-0.86 (a target's jitter moves the acceleration more), DS 0.8535 [0.8383, 0.8701];
# seed 0 the fastest driver measured (efficiency 0.744) at 0.8705, seeds 1-2 0.8490, 0.8411. Not kept.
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
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
  yield_gap: 3.0
