# scratch-lagrangian-following-gap-highway-margin.yml with the time-out priced at the cost multiplier's bound
# (reward.timeout -300 = max_multiplier 3 x cost_scale 100, in place of -100): that config's seeds 1 and 2 stood still
# once the multiplier passed 1, when an event under the 3 s margin (1.8-2.4 x 100) cost more than a time-out (100).
# Priced at the bound, standing never costs less than an event (docs/lab-notes.md, section 35). Only that line
# differs. Under test from 2026-12-25 (seed 1, 200k steps): no result yet.
base: scratch-lagrangian-following-gap-highway-margin
env:
  reward:
    timeout: -300.0
