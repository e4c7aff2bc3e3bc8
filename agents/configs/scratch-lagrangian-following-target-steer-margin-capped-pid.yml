# scratch-lagrangian-following-target-steer-margin-capped-fastlam.yml with a PID-Lagrangian multiplier (Stooke,
# Achiam & Abbeel, 2020): the plain step (0.2 a rollout) stays its integral term, a proportional term adds 30 times
# the recent excess of the training cost over the budget (an excess of 0.03 events an episode, where PPO's cost sits
# once it drives: +0.9) and a derivative term 30 times its recent rise; the bound is raised from 3 to 6. The plain
# step alone reaches its bound of 3 at 400-500k steps with the cost still three times the budget (docs/lab-notes.md,
# section 26): the proportional term prices the excess now, where the integral takes hundreds of rollouts.
# Tried 2026-12-22 (PPO, seed 0, 800k): the multiplier at its bound of 6 within 30k steps, training success down to
# 31% (it crawled) before it drove; from 250k the training cost 0.014-0.033 an episode (the plain step's: 0.03-0.06)
# with the multiplier at 2.7-3.4; tested: DS 0.8587 [0.8445, 0.8710], 98.4% success, 7 at-fault collisions and 2
# violations in 500 episodes (docs/lab-notes.md, section 27). A lower training cost did not carry to the test. Not kept.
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
  max_multiplier: 6.0
  multiplier_kp: 30.0
  multiplier_kd: 30.0
  yield_gap: 3.0
