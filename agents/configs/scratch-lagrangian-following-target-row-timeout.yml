# scratch-lagrangian-following-target-row.yml with the time-out price (reward.timeout, -100: an episode cut short of
# the exit, by the time limit or by SUMO teleporting the ego after 30 s standing). The violation price worked on the
# seed that drove (seed 1: 3 violations in 500 test episodes against AF seed 1's 9), and stopped seed 0 from driving:
# its episodes ended standing, teleported after 30 s, at no price. The time-out price is what let the highway
# backend's from-scratch run drive (docs/lab-notes.md, section 21).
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
    collision: -100.0
    right_of_way: -50.0
    timeout: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
