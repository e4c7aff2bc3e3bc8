# teacher.yml sized for the highway backend, the slower simulator (its imitation phase: 25k steps in
# ~600 s here; SUMO's: 100k in ~400 s): the same recipe with a quarter of the demonstrations per
# DAgger round and n_steps 2048, so that imitation plus 40k PPO steps take about 16 minutes on one
# core (docs/results.md).
safety_layer: true
objective: driving-score
hyperparams:
  learning_rate: 3.0e-4
  n_steps: 2048
  batch_size: 256
  n_epochs: 10
pretrain:
  controller: speed-limit
  steps: 5000
  epochs: 40
  dagger_rounds: 4
  log_std: -2.5
  anchor_steps: 20
  anchor_weight: 1.0
