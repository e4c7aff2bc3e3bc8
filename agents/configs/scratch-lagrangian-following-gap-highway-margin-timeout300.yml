# scratch-lagrangian-following-gap-highway-margin.yml with the time-out priced at the cost multiplier's bound
# (reward.timeout -300 = max_multiplier 3 x cost_scale 100, in place of -100): that config's seeds 1 and 2 stood
# still once the multiplier passed 1, when an event under the 3 s margin (1.8-2.4 x 100) cost more than a time-out
# (100). Priced at the bound, standing never costs less than an event (docs/lab-notes.md, section 35). Only that
# line differs. Tried 2026-12-25 (TRPO, seed 1, 200k steps, resumed once at 178k): it did not stand still (training
# success 0.69-0.94 per 200 episodes after its first 400), but it waited longer as the multiplier rose (2.7 at the
# end): 40-49 time-outs in 200 training episodes over 100-160k steps. Highway family 0: 85% success, 11 time-outs, 1
# at-fault collision and 1 violation, driving score 0.7161 (the tuned lane follower 0.8001, map-limit 0.8509); fresh
# family 28: 76%, 16 time-outs, 0.6583 (map-limit 99%, 0.8674). It is slow (efficiency 0.43-0.46) and not shown safer:
# 22.5 and 72.3 safety events per 1,000 crossings against map-limit's 40.0 and 20.0. Seeds 0 and 2 were stopped at
# 39k and 27k steps to free the cores. Not kept (docs/lab-notes.md, section 36).
base: scratch-lagrangian-following-gap-highway-margin
env:
  reward:
    timeout: -300.0
