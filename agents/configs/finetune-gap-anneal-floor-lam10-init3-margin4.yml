# finetune-gap-anneal-floor-lam10-init3.yml with a 4 s margin in the constraint (`yield_gap` 4.0 in place of 3.0):
# that config's seed 0 scored 0.8891 on families 0-4 with 7 right-of-way violations, each of which zeroes an
# episode (about 0.0018 of the driving score apiece), and its efficiency (0.788) left room for a slower entry. On
# PPO from scratch a 4 s margin halved the events and cost pace (docs/lab-notes.md, sections 26 and 34). Only that
# line differs from -lam10-init3.
# Tried 2026-12-25 (PPO, seeds 0-2, 8 tiled slots, 600k steps, 2,783-3,497 s with three or four other processes on
# the cores): families 0-4, three seeds: 0.8765 [0.8711, 0.8812], 2 at-fault collisions and 7 violations in 1,500
# episodes (6.0 safety events per 1,000 crossings), against its three clones' 0.8646 and 1 / 28 (19.3): the first
# fine-tune shown safer than its warm start (difference -13.3 [-26.7, -1.3]); P(improvement) 0.517 [0.469, 0.568],
# under 0.90. Seed 0 on fresh families 23-26: 0.8796, 2 safety events in 400 episodes against its clone's 0.8529
# and 16. Safe and as slow as its clone (docs/lab-notes.md, section 35).
base: finetune-gap-anneal-floor-lam10-init3
lagrangian:
  yield_gap: 4.0
