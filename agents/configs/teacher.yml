# The best recipe (docs/results.md): distil the privileged speed-limit driver into a policy that acts from the
# Table I observation alone (behaviour cloning, then DAgger rounds in which the student drives and the teacher
# labels), then PPO fine-tuning on the driving score itself (agents.objective) with the safety layer in the loop,
# at a low learning rate and with little exploration noise, so RL improves the clone instead of undoing it.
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
