# scratch-lagrangian-conflict.yml trained on the driving-score objective (agents.objective) in place of the paper's
# reward and its shaping: route progress, each step's quality (efficiency, TTC within bound, comfort, energy, lane
# centering, with the evaluation's weights) and the score's infractions, so that training values speed and headway
# the way the yardstick does. The objective's return is about one per episode (the paper's reward: ~100), so an
# event's Lagrangian price is scaled to it: cost_scale 1 (an event costs up to 3 on top of the objective's own 1).
objective: driving-score
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
env:
  observation: conflict
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 1.0
  max_multiplier: 3.0
