# scratch-lagrangian-following.yml with eq. 2's threshold at 1.5 s (the driving score's own TTC bound) in place of
# the paper's 3 s. The frame's TTC counts a junction foe whose time in the conflict area overlaps the ego's: on the
# approach, a ring car 3-4 s from the entry made R_TTC = 1 - 3 / TTC near 0 while a slower ego (no overlap) kept 1,
# a reason to brake from far away. Profiled (30 episodes), the from-scratch drivers approach at 7-10 m/s on the
# 13.9 m/s arms where map-limit and SUMO's own driver hold 9-13 m/s until the yield line (and gain it back on the
# ring; docs/lab-notes.md, section 20). No test figure uses R_TTC (the score counts TTC >= 1.5 s).
# Tried 2026-12-20 (2 seeds): the approach stayed as slow, DS 0.8359 against the recipe's 0.8518; not kept.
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
    progress: 20.0
    ttc_threshold: 1.5
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
