# scratch-lowstd-extended.yml with two hidden layers of 256 for the actor and the critic (the paper's 64 x 64 may lack
# the capacity to tell a safe gap from an unsafe one among eight cars).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [256, 256]
    log_std_init: -1.0
env:
  observation: extended
  reward:
    collision: -100.0
    progress: 20.0
