# From scratch, the paper's setting: the Table I observation, no imitation, no safety layer; shaping only
# (hyperparams/env.yml's time cost, arrival bonus and collision cost, here -100, plus potential-based shaping on
# route progress, which leaves the optimal policy unchanged).
hyperparams:
  n_steps: 2048
  batch_size: 128
env:
  reward:
    collision: -100.0
    progress: 20.0
