# scratch-ddpg-lagrangian-following.yml with SAC in place of DDPG (`--algo sac`): the same observation, shaping and
# Lagrangian, from scratch, no safety layer; SAC's own settings from hyperparams/sac.yml (its entropy bonus, tuned
# automatically, in place of DDPG's fixed Gaussian noise, whose deterministic actor tested slow and jerky:
# docs/lab-notes.md, section 18).
algo: sac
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
