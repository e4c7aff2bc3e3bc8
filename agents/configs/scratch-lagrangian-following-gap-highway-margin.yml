# scratch-lagrangian-following-highway-timeout.yml with two of the SUMO recipe's fixes: the leader's gap in the
# observation (`following-gap`: the TTC is blind while the ego stands) and a margin in the constraint (`yield_gap`
# 3 s: an entry under 3 s ahead of a priority car counts as an event). The time-out recipe's best seed (TRPO, seed 1,
# 160k steps) reached 94% success on highway family 0 with 5 at-fault collisions and 4 violations, the failures the
# two fixes took on SUMO (docs/lab-notes.md, sections 22, 23 and 29).
# Tried 2026-12-25 (TRPO, one ego): seed 0, 200k steps (4,409 s): highway family 0, 97% success, 2 at-fault
# collisions and 3 violations, driving score 0.7866 against the tuned lane follower's 0.8001 (lane-centering 0.819);
# fresh family 27: 90% and 0.7475, the tuned lane follower 90% and 0.7613;
# seeds 1 and 2 stood still from 60-90k and 100-119k steps (stopped at 92k and 119k): under the margin an event,
# priced at the multiplier (1.8-2.4 x 100), cost more than a time-out (100) (docs/lab-notes.md, section 35).
base: scratch-lagrangian-following-highway-timeout
env:
  observation: following-gap
lagrangian:
  yield_gap: 3.0
