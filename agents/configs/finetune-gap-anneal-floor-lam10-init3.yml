# finetune-gap-anneal-floor-lam10.yml (the cost multiplier bounded at 10) with the multiplier starting at 3, the bound
# CA's multiplier reached by 300k steps, in place of 0.5: asked whether the price of an entry under the margin, paid
# from the first rollout while the actor is still the clone, makes the fine-tune give way where its clone does not.
# Only that line differs from -lam10.
# Tried 2026-12-25 (PPO, seed 0, 8 tiled slots, 600k steps, 1,256 s beside one or two evaluations): the multiplier rose
# from 3 to 6.0, the training cost fell to 0.03-0.06 events an episode; families 0-4: 0.8891 [0.8747, 0.9014], 99.6%
# success, no at-fault collision, 7 violations, lane-centering 0.992 (-lam10 0.956, CA 0.947), P(improvement) over
# its clone 0.625 [0.585, 0.667]; fresh families 23-26: 0.8974 [0.8829, 0.9078], 1 / 3, its clone 0.8529 with 2 / 14:
# the best fine-tune measured, under 0.90 and "less safe" by the rule. Seeds 1 and 2 (same day): 0.8666 (2 / 15) and
# 0.8627 (5 / 10); the three seeds 0.8728 [0.8557, 0.8891], 7 / 32: seed 0's gain does not hold over seeds
# (docs/lab-notes.md, section 34).
base: finetune-gap-anneal-floor-lam10
lagrangian:
  multiplier_init: 3.0
