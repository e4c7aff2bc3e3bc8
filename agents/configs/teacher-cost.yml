# teacher.yml with each safety-layer intervention charged in the training reward (safety_penalty, agents.safety):
# trained with the layer in the loop and nothing to pay, teacher.yml's policies learned to drive faster and let the
# layer brake for them (without the layer: 8 collisions in 100 test episodes against the warm start's 3).
safety_layer: true
safety_penalty: 0.01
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
