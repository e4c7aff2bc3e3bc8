# scratch-lagrangian-following-target-steer-margin-capped-fastlam.yml with a spread of demands across the tiled
# copies of one simulation (train --egos 8 --layout tiled): copies 0, 1, 4, 5 at the scenario's demand, 2 and 6 at
# 1.5 times it, 3 and 7 at twice it (tile_demand, docs/many-vehicles.md). At twice the demand for every copy the
# policy stood (the multiplier at its bound within 90k steps); at 1.5 times it drove and queued better off its own
# roundabout but slower on it (docs/lab-notes.md, section 28). The spread keeps half the slots in the scenario's
# own traffic and shows the others the queues.
# Tried 2026-12-24 (PPO, seeds 0-1): the multiplier at its bound of 3 from the first 100k steps, training success
# 36-50% at 390-400k, the failures time-outs (median episode 168 steps against 78 for the uniform 1.5x recipe): the
# twice-demand copies make it crawl everywhere, as twice the demand for all did. Stopped (docs/lab-notes.md,
# section 29).
tile_demand: [1.0, 1.0, 1.5, 2.0]
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
    action_mean_init: [0.15, 0.0]
env:
  observation: following
  steering_mode: offset
  throttle_mode: acceleration-capped
  reward:
    collision: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.2
  cost_scale: 100.0
  max_multiplier: 3.0
  yield_gap: 3.0
