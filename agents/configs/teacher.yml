# The recipe of docs/results.md: distil the privileged speed-limit driver into a policy that acts from the Table I
# observation alone (behaviour cloning, then DAgger rounds in which the student drives and the teacher labels),
# then PPO on the driving score itself (agents.objective) with the safety layer in the loop and little exploration
# noise; after every rollout, 20 minibatches of behaviour cloning on the demonstrations (the anchor) keep the
# clone's behaviour where the RL signal says nothing.
safety_layer: true
objective: driving-score
hyperparams:
  learning_rate: 3.0e-4
  n_steps: 4096
  batch_size: 256
  n_epochs: 10
pretrain:
  controller: speed-limit
  steps: 20000
  epochs: 40
  dagger_rounds: 4
  log_std: -2.5
  anchor_steps: 20
  anchor_weight: 1.0
