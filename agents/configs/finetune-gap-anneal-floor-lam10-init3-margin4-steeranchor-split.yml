# finetune-gap-anneal-floor-lam10-init3-margin4-steeranchor.yml with one actor network per action dimension
# (`policy_kwargs.split_actions`: a 64 x 64 network for the throttle and another for the steering, in place of one
# 64 x 64 network for both). With the shared network, the steering's anchor kept the lane's centre and comfort but the
# driver slowed and one seed of three collapsed; one reading was that the steering's cloning steps also move the
# hidden layers the throttle's mean reads. Split, they cannot: the throttle learns as under margin4 and the steering
# stays on the clone. Only that line differs from -steeranchor (the clone is another network, so it is trained anew).
# Tried 2026-12-25 (PPO, seeds 0-2, 8 tiled slots, 600k steps, 3,962-4,046 s with three to five other processes on
# the cores): no seed collapsed, lane-centering stayed at 0.999-1.000, comfort 0.933-0.937 against the clones'
# 0.937-0.942; seed 0 slowed (efficiency 0.665 against its clone's 0.732), seeds 1 and 2 sped up (0.747, 0.743).
# Families 0-4: 0.8547, 0.8628, 0.8689; the three seeds 0.8621 [0.8515, 0.8732] against their clones' 0.8652
# [0.8539, 0.8744], 26 safety events in 1,500 episodes against 35, P(improvement) 0.470 [0.384, 0.532]. Not kept
# (docs/lab-notes.md, section 37).
base: finetune-gap-anneal-floor-lam10-init3-margin4-steeranchor
hyperparams:
  policy_kwargs:
    split_actions: true
