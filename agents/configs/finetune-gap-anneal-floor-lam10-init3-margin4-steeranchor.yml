# finetune-gap-anneal-floor-lam10-init3-margin4.yml (the fine-tune shown safer than its clones) with the steering's
# cloning anchor kept for the whole run (`pretrain.steering_anchor_decay` 1.0) while the throttle's fades at 0.95 a
# rollout as before. Every fine-tune measured drove off the lane's centre where its clone does not (margin 3.5, seed
# 0: a mean offset of 0.28 m against 0.00 m; lane-centering 0.958 against 1.000) and lost comfort: the per-episode
# losses that keep its P(improvement) over the clone under 0.5. Only that line differs from -margin4.
# Tried 2026-12-25 (PPO, seeds 0-2, 8 tiled slots, 600k steps, 2,724-3,114 s): lane-centering back to 0.998-1.000 and
# comfort above the clones' (0.945-0.953), but slower (efficiency 0.711 and 0.720 on seeds 0 and 2), the multiplier at
# its bound of 10 by 370-520k steps, and seed 1 collapsed from about 480k steps (147 time-outs and 22 violations in 500
# test episodes). Families 0-4: 0.8704, 0.7062, 0.8503; the three seeds 0.8089 [0.7089, 0.8699] against the clones'
# 0.8646, 49 safety events in 1,500 episodes against 29, P(improvement) 0.480 [0.409, 0.542]. Not kept
# (docs/lab-notes.md, section 36).
base: finetune-gap-anneal-floor-lam10-init3-margin4
pretrain:
  steering_anchor_decay: 1.0
