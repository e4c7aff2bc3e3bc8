# teacher.yml's recipe with TRPO (sb3-contrib) in place of PPO: the same DAgger warm start, the
# driving-score objective, the safety layer and the cloning anchor; TRPO's own step size (target_kl)
# instead of PPO's clipped epochs (docs/lab-notes.md).
safety_layer: true
objective: driving-score
hyperparams:
  n_steps: 4096
  batch_size: 256
pretrain:
  controller: speed-limit
  steps: 20000
  epochs: 40
  dagger_rounds: 4
  log_std: -2.5
  anchor_steps: 20
  anchor_weight: 1.0
