# Tried 2026-12-18 (seed 0) and kept as an ablation: DS 0.8555 against its warm start's 0.8624 (docs/lab-notes.md,
# section 19).
# Fine-tuning from the clone, without the safety layer: a DAgger clone of the honest map-limit driver (the
# following observation, which holds the map's limits it reads), then RL on scratch-lagrangian-following.yml's
# shaped reward and Lagrangian. Against the collapse of fine-tuning (the policy's first updates made with a
# critic fitted to the demonstrator's returns): the critic learns alone for the first 5 rollouts (PIRLNav's
# critic warm-up), and the cloning anchor decays by 0.95 a rollout (DAPG) instead of holding the policy to the
# demonstrator for the whole run. No safety layer in training.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
env:
  observation: following
  reward:
    collision: -100.0
    progress: 20.0
pretrain:
  controller: map-limit
  steps: 20000
  epochs: 40
  dagger_rounds: 3
  log_std: -2.0
  anchor_steps: 20
  anchor_weight: 1.0
  anchor_decay: 0.95
  actor_frozen_rollouts: 5
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
