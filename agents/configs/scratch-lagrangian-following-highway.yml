# Tried 2026-12-18 (seed 0, TRPO, 150k steps): it learned to stand still, 0% success (docs/lab-notes.md, section 19).
# scratch-lagrangian-following.yml for the highway-env backend, where the ego's bicycle model can leave the road
# (SUMO's sublane model keeps the car on its lane): leaving the road is priced as a collision is (an off-road episode
# ends and scores 0, but without a price it only ends the reward's stream), and the exploration starts narrower
# (std 0.22 instead of 0.37). On the SUMO recipe as it is, every one of the first 1,800 highway episodes ended off
# the road within ~30 m, and the episodes grew shorter as training went on (docs/lab-notes.md, section 19).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.5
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
