# scratch-lagrangian-following-highway-timeout.yml (section 21's time-out recipe) with the leader's gap in the
# observation (`observation: following-gap`) and no margin: the 2 s rule of right of way, as in the time-out recipe.
# scratch-lagrangian-following-gap-highway-margin.yml added both the gap and a 3 s margin; two of its three seeds
# stood still once the margin's events (0.3-0.5 an episode) priced a crossing above a time-out. This isolates the
# gap (docs/lab-notes.md, sections 21, 22 and 35).
# Tried 2026-12-25 (TRPO, seeds 0-2, 200k steps): two seeds of three wait or stand. Seed 0's training success rose to
# 0.82-0.86 per 100 episodes by 35k steps, then fell to 0.23-0.41 from 87k on (highway family 0: 35%, 52 time-outs;
# family 28: 21%); seed 1 stood still from 90k (family 0: 0%, every episode a time-out); seed 2 drove (family 0: 88%,
# driving score 0.7234; family 28: 91%, 0.7346; the tuned lane follower 0.8001 and 0.7575). Not kept
# (docs/lab-notes.md, section 36).
base: scratch-lagrangian-following-highway-timeout
env:
  observation: following-gap
