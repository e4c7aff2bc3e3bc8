# teacher.yml for DDPG: the same distillation of the speed-limit driver (the actor cloned, both Q-networks fitted
# to the demonstrations' returns), then DDPG on the driving score with the safety layer in the loop, a low
# learning rate and little exploration noise, and the behaviour-cloning anchor.
safety_layer: true
objective: driving-score
hyperparams:
  learning_rate: 1.0e-4
  learning_starts: 2000
  action_noise_sigma: 0.05
pretrain:
  controller: speed-limit
  steps: 20000
  epochs: 40
  dagger_rounds: 4
  anchor_steps: 1  # DDPG's rollout is one step (train_freq 1): one minibatch of cloning per gradient step
  anchor_weight: 1.0
