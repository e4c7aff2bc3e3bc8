# finetune-gap-anneal-floor-lam10-init3.yml with a 4 s margin in the constraint (`yield_gap` 4.0 in place of 3.0):
# that config's seed 0 scored 0.8891 on families 0-4 with 7 right-of-way violations, each of which zeroes an
# episode (about 0.0018 of the driving score apiece), and its efficiency (0.788) left room for a slower entry. On
# PPO from scratch a 4 s margin halved the events and cost pace (docs/lab-notes.md, sections 26 and 34). Only that
# line differs from -lam10-init3.
base: finetune-gap-anneal-floor-lam10-init3
lagrangian:
  yield_gap: 4.0
