# Ablation of teacher.yml (docs/results.md): the same distillation of the speed-limit driver, then PPO on the
# driving score at a low learning rate (5e-5, n_steps 2048, 5 epochs) and without the behaviour-cloning anchor.
# Measured: the final models drift from the clone (lane-centering 1.00 -> 0.89) and do not beat the warm start.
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
