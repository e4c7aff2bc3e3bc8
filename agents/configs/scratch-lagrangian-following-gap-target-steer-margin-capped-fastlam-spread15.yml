# scratch-lagrangian-following-gap-target-steer-margin-capped-fastlam.yml with half its tiled copies at 1.5 times the
# scenario's demand (tile_demand, train --egos 8 --layout tiled: copies 0, 2, 4, 6 at the scenario's demand, 1, 3, 5,
# 7 at 1.5 times it). Trained at 1.5 times the demand for every copy the following-gap observation drove better off
# its own roundabout (fivearm 94-95%) and one seed of two was slow on it; at the scenario's demand it is as fast as
# the recipe without the gap and no better off it; a spread up to twice the demand crawled (docs/lab-notes.md,
# section 29). This keeps half the slots at the roundabout's own pace and shows the other half queues.
# Tried 2026-12-24 (PPO, seeds 0-2, 800k, 1,165-1,445 s): DS 0.8586 [0.8422, 0.8738], 21.3 events per 1,000
# crossings; fivearm 94.3% [91.7, 96.7] (families 0 and 14), roundabout2 97.7%: the uniform 1.5x config's figures
# (docs/lab-notes.md, section 29).
tile_demand: [1.0, 1.5]
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
    action_mean_init: [0.15, 0.0]
env:
  observation: following-gap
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
