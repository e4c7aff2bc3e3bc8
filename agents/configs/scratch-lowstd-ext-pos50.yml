# scratch-lowstd-extended.yml with positions divided by 50 m instead of 150 m: the cars that matter (5-30 m away)
# read 0.1-0.6 instead of 0.03-0.2 (beyond 50 m a position is clipped to 1; the sensing radius is 60 m).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
env:
  observation: extended
  position_scale: 50.0
  reward:
    collision: -100.0
    progress: 20.0
