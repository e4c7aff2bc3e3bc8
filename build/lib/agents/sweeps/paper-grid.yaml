# The paper tunes by grid search; this grid adds seeds so every configuration gets a confidence interval.
# sweep agents/sweeps/paper-grid.yaml              (local Ray instance)
# sweep agents/sweeps/paper-grid.yaml --address ray://head:10001
backend: sumo
scenario: roundabout
total_timesteps: 200000
episodes: 50
seeds: [0, 1, 2]
grid:
  algo: [ppo, trpo]
  hyperparams.learning_rate: [3.0e-4, 1.0e-3]
