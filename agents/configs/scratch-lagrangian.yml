# scratch-lowstd-extended.yml with constrained RL (agents.lagrangian): each safety event (an at-fault collision, a
# right-of-way violation) costs a learned multiplier x 100 on top of the shaping, the multiplier rising while the policy
# causes more than 1 event per 100 training episodes (PPO-Lagrangian).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
env:
  observation: extended
  reward:
    collision: -100.0
    progress: 20.0
# A first try with multiplier_lr 2.0 and no tighter bound drove the multiplier to 16.8 within 140k steps and the policy
# to stand still (0% success, no events): a slower step and a bound of 3 (an event costing at most 300) instead.
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
