# finetune-capped.yml without the 3 s margin in the constraint (lagrangian.yield_gap at the evaluation's 2 s). The
# clone of map-limit takes entries 2-3 s ahead of a priority car as map-limit does (its 5th-percentile gap 2.2 s),
# so under the margin nearly every such entry cost an event: the fine-tune's training cost stayed at 0.05-0.13
# events an episode against the 0.01 budget, the multiplier sat at its bound of 3 from 300k steps, and by 600k the
# policy had learned to wait (78.6% test success; its 300k checkpoint 0.8666 against the clone's 0.8625, P(improve)
# 0.506 [0.467, 0.546]; docs/lab-notes.md, section 27). Without the margin the clone starts near the budget and the
# fine-tune can spend the constraint's slack on pace.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
env:
  observation: following
  steering_mode: offset
  throttle_mode: acceleration-capped
  reward:
    collision: -100.0
    progress: 20.0
pretrain:
  controller: map-limit
  steps: 20000
  epochs: 40
  dagger_rounds: 3
  log_std: -2.0
  steering_log_std: -3.0
  anchor_steps: 20
  anchor_weight: 1.0
  anchor_decay: 0.95
  actor_frozen_rollouts: 5
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.2
  cost_scale: 100.0
  max_multiplier: 3.0
