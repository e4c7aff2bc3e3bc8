# From scratch, the paper's setting (the Table I observation, no imitation, no safety layer), trained on the
# driving-score objective (agents.objective): a shaping of the reward that counts route progress, each step's
# quality and at-fault collisions the way the evaluation's headline score does.
objective: driving-score
hyperparams:
  n_steps: 2048
  batch_size: 128
