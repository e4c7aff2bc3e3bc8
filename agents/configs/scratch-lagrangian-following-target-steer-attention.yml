# scratch-lagrangian-following-target-steer.yml with the social-attention extractor (Leurent & Mercat, 2019;
# agents/extractors.py) in place of the flattened observation: one encoder for every neighbour row and the ego's
# attention over them, so a car is weighed by what it does, not by the nearest-first slot it sits in.
# Tried 2026-12-22 (seed 0, stopped at 200k; about 4x slower to train than the MLP here): tighter gaps at test
# (18 violations in 500 episodes), DS 0.8310. Not the recipe.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
    features_extractor: social-attention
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
