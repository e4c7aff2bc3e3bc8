# Ablation (docs/results.md): teacher-lowlr.yml with the behaviour-cloning anchor of teacher.yml (20 minibatches
# on the demonstrations after every rollout), at the low learning rate.
safety_layer: true
objective: driving-score
hyperparams:
  learning_rate: 5.0e-5
  n_steps: 2048
  batch_size: 256
  n_epochs: 5
pretrain:
  controller: speed-limit
  steps: 20000
  epochs: 40
  dagger_rounds: 4
  log_std: -2.5
  anchor_steps: 20
  anchor_weight: 1.0
