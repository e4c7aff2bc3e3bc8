# scratch-lagrangian-following-gap-target-steer-margin-capped-fastlam.yml with the learning rate annealed linearly
# from 3e-4 to 3e-5 over the run (`learning_rate_final`): the recipe's seeds spread widely (0.8646-0.8867 on the
# roundabout) and a run's checkpoints 400k apart differ as much (docs/lab-notes.md, section 28: 0.8892 at 800k,
# 0.8835 at 1.2M); a falling step size is the usual way to let PPO settle where it is at the end of a run.
# Tried 2026-12-24 (PPO, seeds 0-2, 800k, 980-1,156 s): DS 0.8867 [0.8770, 0.8948] on families 0-4 (seeds 0.8914,
# 0.8815, 0.8871; the constant rate's 0.8784), 12.7 safety events per 1,000 crossings (the constant rate's 27.3;
# map-limit 8.0); fresh family 15: 0.8755 against map-limit's 0.8616 (docs/lab-notes.md, section 30).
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
