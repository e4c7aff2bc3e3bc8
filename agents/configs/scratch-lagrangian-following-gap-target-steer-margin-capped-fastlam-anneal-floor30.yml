# scratch-lagrangian-following-gap-target-steer-margin-capped-fastlam-anneal.yml with a low floor on success
# (`lagrangian.min_success` 0.3, `success_lr` 2): the floor's multiplier stays at 0, and the run is the annealed
# recipe's to the transition, for as long as at least 30% of each rollout's training episodes arrive (a driving seed's
# rollouts dip to 0.38-0.5 early on); it pays arrivals only when a seed falls towards the standstill of
# docs/lab-notes.md, section 31. The floor at 0.9 (-anneal-floor.yml) pays them on every seed for the first 200k
# steps, and changes what the driving seeds learn.
# Tried 2026-12-24: seed 6 trained episode for episode as without the floor (1,901 episodes to 160k steps, the
# multiplier never above 0 to 233k); seed 4, the seed that stands without a floor, was held near it (0.1-0.65 of a rollout's
# episodes arriving from 130k to 235k steps, the multiplier swinging between 0 and 3), stopped: a floor holds the
# share at the floor, it does not pull a falling driver back to driving. Not a recipe (docs/lab-notes.md, section 31).
hyperparams:
  learning_rate: 3.0e-4
  learning_rate_final: 3.0e-5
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
  min_success: 0.3
  success_lr: 2.0
  max_success_multiplier: 3.0
