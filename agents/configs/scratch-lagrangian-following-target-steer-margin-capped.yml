# scratch-lagrangian-following-target-steer-margin-push.yml with the acceleration capped at the speed the road
# allows looking ahead (env.throttle_mode: acceleration-capped, a speed assistant). The acceleration drivers of
# that recipe ride as smoothly as map-limit (comfort 0.94-0.95) but run over the ring's limits: the shipped TRPO
# from scratch is above its lane's limit on 20% of its steps, where eq. 5 pays less than 1 (its efficiency 0.732
# would be 0.756 capped, 20 test episodes); a target speed that looks ahead removed the speeding and cost comfort
# (0.85-0.86: a target's change moves the acceleration 2.3-4.6x as much; docs/lab-notes.md, section 25). Here the
# throttle stays an acceleration and only the speeding is taken away.
# Tried 2026-12-22 (TRPO, seeds 0-3, 400k steps): DS 0.8690 [0.8588, 0.8762], 7.0 [1.0, 17.0] safety events per
# 1,000 test crossings, P(improvement) over map-limit 0.487 [0.447, 0.526]; fresh family 10: 0.8777, no event in
# 400 episodes. PPO (seeds 0-1): 0.8691, faster (efficiency 0.738) with 24.0 events per 1,000. Kept.
# PPO to 800k steps (seeds 0-1 resumed, 2-3 in one go; 2026-12-22): 0.8760 [0.8656, 0.8868], 16.5 [5.0, 29.0] events
# per 1,000, efficiency 0.739; fresh family 11: 0.8791 (map-limit 0.8463); seed 1 shipped as roundabout-sumo-ppo-scratch.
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
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
  yield_gap: 3.0
