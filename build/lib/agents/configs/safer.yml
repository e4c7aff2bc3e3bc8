# A heavier collision penalty than the default shaping (hyperparams/env.yml: -20).
# Measured (500k steps, SUMO roundabout): no better than -20 (PPO 78%, TRPO 84% test success).
env:
  reward:
    collision: -50.0
