# finetune-gap-anneal-floor.yml (CA) with the cost multiplier's bound at 10 in place of 3: CA's multiplier sat at
# its bound of 3 from 300k steps with its training cost over the limit (0.03-0.15 events an episode against 0.01),
# so the constraint asked for more than the bound let it pay. Asked whether a higher bound makes the fine-tune give
# way where its clone does not; the floor on success is there to price the standstill a heavier cost could buy.
# Only that line differs from CA.
# Tried 2026-12-25 (PPO, seed 0, 8 tiled slots, 600k steps, 3,305 s with three other runs on the two cores): the
# multiplier passed 3 at about 200k steps and ended at 5.9, the training cost 0.08-0.11 events an episode (over the
# limit throughout); families 0-4: 0.8867 [0.8711, 0.8995], 100% success, no collision, 10 violations (CA: 0.8794,
# 0 / 14); fresh families 23-26: 0.8841 [0.8591, 0.9070], 1 / 8, its clone 0.8529 with 2 / 14 (docs/lab-notes.md,
# section 34).
base: finetune-gap-anneal-floor
lagrangian:
  max_multiplier: 10.0
