# scratch-lagrangian-following-target-steer-margin-capped-fastlam.yml with the "following-gap" observation (the
# following row also reads the leader's bumper gap and closing speed; the TTC is blind while the ego stands behind a
# standing car, the failure replayed off the roundabout, docs/lab-notes.md, sections 28-29), at the scenario's own
# demand.
# Tried 2026-12-24 (PPO, seeds 0-2, 800k, 894-1,036 s): DS 0.8784 [0.8624, 0.8924] (without the gap 0.8764),
# 27.3 events per 1,000 crossings; fivearm 90-97% a seed and family (without the gap 85-89%), roundabout2 96.8%
# (docs/lab-notes.md, section 29): the gap helps off the roundabout when the training traffic queues (the 1.5x
# config).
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
