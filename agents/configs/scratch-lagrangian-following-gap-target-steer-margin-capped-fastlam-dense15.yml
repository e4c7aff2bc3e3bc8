# scratch-lagrangian-following-target-steer-margin-capped-fastlam-dense15.yml with the "following-gap" observation:
# the following row also reads the leader's bumper gap and closing speed. The replays of the from-scratch drivers'
# at-fault collisions off their own roundabout (docs/lab-notes.md, section 28) were nearly all a creep into a
# standing car in a queue, where the TTC reads "nothing closes in" while the ego stands. Trained at 1.5 times the
# scenario's demand, where queues form; evaluate with --demand 1 for the scenario's own traffic.
# Tried 2026-12-24 (PPO, seeds 0-2, 800k, 1,403-1,448 s): off its own roundabout the steadiest driver measured,
# fivearm 93-95% on every seed on families 0 and 14 (pooled 94.2% [92.2, 96.2], 3.2 at-fault collisions per 100
# episodes; map-limit 87.0%, 11.5; the shipped from-scratch PPO 88.5%, 8), roundabout2 97.7%, twice the demand
# 95-96%; on it DS 0.8626 [0.8426, 0.8850], 30 events per 1,000 crossings (docs/lab-notes.md, section 29).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
    action_mean_init: [0.15, 0.0]
env:
  demand_scale: 1.5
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
