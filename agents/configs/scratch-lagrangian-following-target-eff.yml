# scratch-lagrangian-following-target-steer.yml with eq. 12's efficiency weight doubled (0.25 -> 0.5). The target
# steering's best seeds lose to SUMO's own driver mostly on efficiency (0.716 against 0.761 on family 0; the
# driving score weighs efficiency 5 in 14, eq. 12 0.25 in 1): a try at whether the training reward's price of
# slowness, not the policy class, is what holds the learned driver at map-limit's pace (docs/lab-notes.md, section 22).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
env:
  observation: following
  steering_mode: offset
  reward:
    efficient: 0.5
    collision: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
