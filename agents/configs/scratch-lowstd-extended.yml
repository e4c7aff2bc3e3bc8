# scratch-lowstd.yml on the extended observation (Table I plus the lane's and the next lane's limits, the distance to
# the lane's end, the in-path TTC and the route share: road signs, the map and observed cars, nothing privileged).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
env:
  observation: extended
  reward:
    collision: -100.0
    progress: 20.0
