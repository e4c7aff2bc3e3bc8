# scratch-lagrangian-following-highway-timeout.yml (section 21's time-out recipe) with the leader's gap in the
# observation (`observation: following-gap`) and no margin: the 2 s rule of right of way, as in the time-out recipe.
# scratch-lagrangian-following-gap-highway-margin.yml added both the gap and a 3 s margin; two of its three seeds
# stood still once the margin's events (0.3-0.5 an episode) priced a crossing above a time-out. This isolates the
# gap (docs/lab-notes.md, sections 21, 22 and 35).
# Under test from 2026-12-25 (TRPO, seed 0, 200k steps): no result yet.
base: scratch-lagrangian-following-highway-timeout
env:
  observation: following-gap
