# scratch-lagrangian-following-highway-timeout.yml with two of the SUMO recipe's fixes: the leader's gap in the
# observation (`following-gap`: the TTC is blind while the ego stands) and a margin in the constraint (`yield_gap`
# 3 s: an entry under 3 s ahead of a priority car counts as an event). The time-out recipe's best seed (TRPO, seed 1,
# 160k steps) reached 94% success on highway family 0 with 5 at-fault collisions and 4 violations, the failures the
# two fixes took on SUMO (docs/lab-notes.md, sections 22, 23 and 29).
base: scratch-lagrangian-following-highway-timeout
env:
  observation: following-gap
lagrangian:
  yield_gap: 3.0
