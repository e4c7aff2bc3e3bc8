# Tried 2026-12-17 and kept as an ablation: it stands still (0% training success over 217k steps, seed 0; a price of
# -100 per violation from the first step makes not entering the best early policy). docs/lab-notes.md, section 18.
# scratch-lagrangian-following.yml with a right-of-way violation costing what an at-fault collision costs (-100):
# the driving score zeroes an episode for either. On the following observation the multiplier stayed near 1 (the
# rollouts' cost close to the budget), so a violation cost about half what a collision did, and violations were most
# of what was left (docs/lab-notes.md, section 18).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
env:
  observation: following
  reward:
    collision: -100.0
    right_of_way: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
