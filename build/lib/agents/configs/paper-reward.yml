# Train on the paper's integrated reward exactly (eq. 12), without the shaping of hyperparams/env.yml.
env:
  reward:
    offset: 0.0
    collision: 0.0
    arrive: 1.0
