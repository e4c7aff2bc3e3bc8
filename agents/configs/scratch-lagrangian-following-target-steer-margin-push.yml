# scratch-lagrangian-following-target-steer-margin.yml with the policy's mean throttle starting at 0.15 (as the
# highway recipe's): with the 3 s margin one seed in four never drove (its episodes stood at the entry from the
# start, docs/lab-notes.md, section 23); a policy that starts by rolling forward meets the exit before the time
# penalty teaches it to stand.
# Tried 2026-12-22 (seeds 0-3, 400k steps): every seed drives (the margin alone: 3 of 4), 5.5 [1.0, 11.0] safety
# events per 1,000 test crossings, DS 0.8656 [0.8605, 0.8697], the margin's driving seeds' figures.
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
