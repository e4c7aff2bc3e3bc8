# finetune-gap-anneal-floor.yml (CA) with the throttle's exploration after cloning at the from-scratch recipe's
# (log std -1.0, std 0.37, where CA's -2.0 gives 0.14): asked whether CA kept its clone's entries 2-3 s ahead of a
# priority car (10 violations in 500 test episodes, CA's own 14) because too little exploration on the throttle
# reached the waits that the margin's cost asks for. Only that line differs from CA.
# Tried 2026-12-25 (PPO, seed 0, 8 tiled slots, 600k steps, 3,309 s with three other runs on the two cores):
# families 0-4: 0.8723 [0.8549, 0.8867], 99.4% success, 3 at-fault collisions and 7 violations, comfort 0.920 (CA
# 0.932): the wider exploration bought collisions, not waits. Not kept (docs/lab-notes.md, section 34).
base: finetune-gap-anneal-floor
pretrain:
  log_std: -1.0
