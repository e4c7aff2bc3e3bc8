# scratch-lagrangian-following-highway-timeout.yml (section 21's time-out recipe) with the leader's gap in the
# observation (`observation: following-gap`) and no margin: the 2 s rule of right of way, as in the time-out recipe.
# scratch-lagrangian-following-gap-highway-margin.yml added both the gap and a 3 s margin; two of its three seeds
# stood still once the margin's events (0.3-0.5 an episode) priced a crossing above a time-out. This isolates the
# gap (docs/lab-notes.md, sections 21, 22 and 35).
# Tried 2026-12-25 (TRPO, seed 0, 200k steps): it waited without the margin too. Training success rose to 0.82-0.86
# per 100 episodes by 35k steps, then fell to 0.23-0.41 from 87k on, 39-77 of every 100 episodes time-outs, with the
# multiplier at 1.0-1.2. Highway family 0: 35% success (52 time-outs, 4 at-fault collisions, 6 off the road), driving
# score 0.2889; family 28: 21%, 0.1917. Not kept (docs/lab-notes.md, section 36).
base: scratch-lagrangian-following-highway-timeout
env:
  observation: following-gap
