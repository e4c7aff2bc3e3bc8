# scratch-ddpg-lagrangian.yml on the following observation (the conflict observation plus the frame's TTC and its
# urgency, docs/lab-notes.md, section 18). That config's own notes:
# scratch-lagrangian.yml's recipe for DDPG, from scratch (no imitation, no safety layer): the extended observation,
# the shaping of scratch.yml and the learned price per safety event; DDPG's own settings from hyperparams/ddpg.yml
# with exploration noise 0.2 (std of the Gaussian on each action). Its multiplier steps once per 2,048 env steps
# (agents.lagrangian: an off-policy rollout is one step).
env:
  observation: following
  reward:
    collision: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
