# scratch-lagrangian-following-highway.yml with the exploration narrowed on the steering only: the Gaussian starts
# with std exp(-1.0) = 0.37 on the throttle (the SUMO recipe's) and exp(-3.0) = 0.05 on the lateral command. On the
# highway backend the ego's bicycle model leaves the road under SUMO's lateral noise within ~30 m (an off-road
# episode ends and scores 0), and priced as a collision the policy learned to stand still (docs/lab-notes.md,
# section 19); SUMO's sublane model keeps the car on its lane whatever the noise, so the recipe never met this.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
env:
  observation: following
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
