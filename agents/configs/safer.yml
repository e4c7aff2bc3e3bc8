# A heavier collision penalty than the default shaping (hyperparams/env.yml: -20).
env:
  reward:
    collision: -50.0
