# scratch-lagrangian-following-gap-highway-margin.yml with the floor on success of the SUMO recipe (min_success 0.9,
# success_lr 0.25): with the 3 s margin a violation costs the multiplier's price (1.8 x 100 by 90k steps), more than
# a time-out (100), and that config's seed 1 stood still from about 70k steps (2% training success over its last
# 100 episodes at 92k, stopped there). The floor pays arrivals while training success is under 0.9
# (docs/lab-notes.md, sections 31 and 35).
# Tried 2026-12-25 (TRPO, seed 1, stopped at 53k steps): training success fell to 0 by 50k steps in episodes of
# 16 steps: the floor paid arrivals and the driver collided at the entries, as in section 32. Not kept.
base: scratch-lagrangian-following-gap-highway-margin
lagrangian:
  min_success: 0.9
  success_lr: 0.25
  max_success_multiplier: 3.0
