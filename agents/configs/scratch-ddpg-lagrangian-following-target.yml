# scratch-ddpg-lagrangian-following.yml with the steering as a target offset from the lane's centre
# (env.steering_mode: offset) and a narrow steering noise, TRPO's best variant carried over to DDPG
# (scratch-lagrangian-following-target-steer.yml: steering std 0.05, throttle 0.37; docs/lab-notes.md, section 21).
# DDPG's exploration is a Gaussian added to its deterministic action: 0.2 on the throttle as before, 0.05 on the
# steering (0.05 lane widths, ~0.16 m of target noise), so that the actor's steering, the line itself, is what
# the critic learns about rather than a noise as wide as a lane.
hyperparams:
  action_noise_sigma: [0.2, 0.05]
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
