# scratch-lowstd-extended.yml with a penalty per right-of-way violation (reward.right_of_way; sumo_env.frame): every
# entry ahead of a priority car under 2 s away costs 50, the half of a collision's 100, so the learner is told a gap was
# too short on every such entry, not only on the few that end in a collision.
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
    right_of_way: -50.0
    progress: 20.0
