# scratch-lagrangian-following-target-steer-margin.yml with the standstill priced (reward.timeout -100, as the
# highway recipe): with the 3 s margin one seed (seed 1) stayed at a standstill for 200k steps, the
# equilibrium a price per entry can make cheaper than driving; priced as a collision, standing still loses to
# driving (docs/lab-notes.md, section 23).
# Tried 2026-12-22 (seed 1): 0% training success to 172k steps (stopped); the price did not end the standstill.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
env:
  observation: following
  steering_mode: offset
  reward:
    collision: -100.0
    progress: 20.0
    timeout: -100.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
  yield_gap: 3.0
