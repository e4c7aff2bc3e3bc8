# scratch-lagrangian-following-highway-timeout.yml (TRPO's three seeds there: 89%, 94%, 74% success) with the floor
# on success of the SUMO recipe (`lagrangian.min_success` 0.9, `success_lr` 0.25): a multiplier that pays each
# arrival while fewer than 90% of a rollout's episodes arrive. Runs on this backend stood at times (section 21's
# before the time-out was priced, the capped variant by 40k steps); the floor prices that (docs/lab-notes.md, sections 21, 27, 31).
# Tried 2026-12-24 (TRPO, seed 0, stopped at 43k steps): here the failure is collisions, not a standstill (0.3-0.9
# events an episode), and the floor paid arrivals up to 1.78 x 100; training success 0.50-0.62 where the recipe
# without it had 0.60-0.86; highway family 0: 78% success, 18 at-fault collisions (docs/lab-notes.md, section 32).
# Not kept.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.5
    action_mean_init: [0.15, 0.0]
env:
  observation: following
  steering_mode: offset
  reward:
    collision: -100.0
    off_road: -100.0
    timeout: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
  min_success: 0.9
  success_lr: 0.25
  max_success_multiplier: 3.0
