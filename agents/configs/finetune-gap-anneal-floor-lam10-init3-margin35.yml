# finetune-gap-anneal-floor-lam10-init3.yml with a 3.5 s margin in the constraint (`yield_gap` 3.5), between the
# 3 s of -lam10-init3 (fast, 0.774 efficiency over three seeds, and 39 safety events in 1,500 episodes) and the
# 4 s of -margin4 (9 events, and as slow as its clone, 0.732). Only that line differs from -lam10-init3
# (docs/lab-notes.md, sections 34 and 35).
# Under test from 2026-12-25 (PPO, seed 0, 8 tiled slots, 600k steps): no result yet.
base: finetune-gap-anneal-floor-lam10-init3
lagrangian:
  yield_gap: 3.5
