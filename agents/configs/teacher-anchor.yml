# teacher.yml with an anchor: after every PPO rollout, 20 minibatches of behaviour cloning on the demonstrations
# at the RL learning rate, so the policy keeps the demonstrator's behaviour where the RL signal says nothing (in
# teacher.yml's runs its steering drifted: lane-centering 1.00 -> 0.89) and RL moves it only where it pays.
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
