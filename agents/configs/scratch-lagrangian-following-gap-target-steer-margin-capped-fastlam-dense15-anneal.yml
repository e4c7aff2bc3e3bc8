# scratch-lagrangian-following-gap-target-steer-margin-capped-fastlam-dense15.yml (trained at 1.5 times the
# scenario's demand, the recipe for drivers that must leave their roundabout) with the learning rate annealed
# linearly from 3e-4 to 3e-5 over the run (`learning_rate_final`), as in the -anneal config.
# Tried 2026-12-24 (PPO, 800k): seed 0 stopped driving by 50k steps and stood to the end (0% success, 3,058 s),
# the standstill of docs/lab-notes.md, section 31; seed 1 drove (98% training success), its evaluation lost with
# the session that ran it. Not a recipe without the success floor: with it (-dense15-anneal-floor-slow.yml) seed 0
# drives (docs/lab-notes.md, section 32).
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
