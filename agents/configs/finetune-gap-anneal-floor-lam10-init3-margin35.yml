# finetune-gap-anneal-floor-lam10-init3.yml with a 3.5 s margin in the constraint (`yield_gap` 3.5), between the
# 3 s of -lam10-init3 (fast, 0.774 efficiency over three seeds, and 39 safety events in 1,500 episodes) and the
# 4 s of -margin4 (9 events, and as slow as its clone, 0.732). Only that line differs from -lam10-init3
# (docs/lab-notes.md, sections 34 and 35).
# Tried 2026-12-25 (PPO, seeds 0-2, 8 tiled slots, 600k steps, 1,928-2,689 s): families 0-4, seed 0 0.8762 with 4
# violations (its clone 0.8689 with 10), seeds 1 and 2 slower than their clones (efficiency 0.657 and 0.647) and
# under them (0.8439, 0.8396); the three seeds 0.8532 [0.8362, 0.8759] against the clones' 0.8646, 12.0 safety events
# per 1,000 crossings against 19.3, P(improvement) 0.393 [0.300, 0.514]. Not between the two margins; not kept
# (docs/lab-notes.md, section 36).
base: finetune-gap-anneal-floor-lam10-init3
lagrangian:
  yield_gap: 3.5
