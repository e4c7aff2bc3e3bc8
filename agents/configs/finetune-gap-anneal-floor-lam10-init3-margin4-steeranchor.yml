# finetune-gap-anneal-floor-lam10-init3-margin4.yml (the fine-tune shown safer than its clones) with the steering's
# cloning anchor kept for the whole run (`pretrain.steering_anchor_decay` 1.0) while the throttle's fades at 0.95 a
# rollout as before. Every fine-tune measured held a steady lane offset its clone does not (margin 3.5, seed 0: 0.28
# m against 0.00 m; lane-centering 0.958 against 1.000) and lost comfort: the per-episode losses that keep its
# P(improvement) over the clone under 0.5. Only that line differs from -margin4.
# Under test from 2026-12-25 (PPO, seeds 0 and 1, 8 tiled slots, 600k steps): no result yet.
base: finetune-gap-anneal-floor-lam10-init3-margin4
pretrain:
  steering_anchor_decay: 1.0
