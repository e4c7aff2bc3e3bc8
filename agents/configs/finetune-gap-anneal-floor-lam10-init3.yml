# finetune-gap-anneal-floor-lam10.yml (the cost multiplier bounded at 10) with the multiplier starting at 3, the bound
# CA's multiplier reached by 300k steps, in place of 0.5: asked whether the price of an entry under the margin, paid
# from the first rollout while the actor is still the clone, makes the fine-tune give way where its clone does not.
# Only that line differs from -lam10.
hyperparams:
  learning_rate: 3.0e-4
  learning_rate_final: 3.0e-5
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
env:
  observation: following-gap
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
  multiplier_init: 3.0
  multiplier_lr: 0.2
  cost_scale: 100.0
  max_multiplier: 10.0
  yield_gap: 3.0
  min_success: 0.9
  success_lr: 0.25
  max_success_multiplier: 3.0
