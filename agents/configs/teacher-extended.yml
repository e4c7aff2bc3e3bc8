# teacher.yml on the extended observation (Table I plus a row of the lane's and the next lane's speed
# limits, the distance to the lane's end, the in-path TTC and the route share): the ablation of
# whether the clone and PPO gain from seeing what the privileged teacher reads (docs/lab-notes.md).
safety_layer: true
objective: driving-score
env:
  observation: extended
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
