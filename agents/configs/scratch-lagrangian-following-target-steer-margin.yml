# scratch-lagrangian-following-target-steer.yml with a margin in the constraint: an entry ahead of a priority
# vehicle under 3 s from the conflict point costs an event (lagrangian.yield_gap; the evaluation's violation is
# under 2 s). The recipe's deterministic policy commits 1-2% violations at test (26 in 1,500 episodes), the
# events that keep it from a driving score of 0.88 (its episodes without an event average 0.879); its training
# episodes, driven with exploration noise, meet the 1% budget at the multiplier's equilibrium, so the test policy
# sits at the rule's edge (docs/lab-notes.md, section 23).
# Tried 2026-12-22 (seeds 0-3, 400k steps): the three seeds that drive, 9 safety events in 1,500 test episodes
# (the recipe without the margin: 27) and slower, DS 0.8651; seed 1 never drove (0% training success to 200k).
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
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.1
  cost_scale: 100.0
  max_multiplier: 3.0
  yield_gap: 3.0
