# scratch-lagrangian-following-target-steer-margin-capped.yml with the multiplier's step doubled (0.1 -> 0.2 per
# rollout). PPO on the capped recipe keeps its training cost at 0.02-0.06 an episode, above the 0.01 budget, to
# 800k steps, its multiplier still climbing (1.8-2.4 at 800k; TRPO's settles at 0.95-1.25 by 400k); two of four
# seeds commit 24-26 safety events per 1,000 test crossings (docs/lab-notes.md, section 26). A faster multiplier
# prices the events sooner.
# Tried 2026-12-22 (PPO, seeds 0-1, 800k): DS 0.8846 [0.8685, 0.8966], 18.0 [3.0, 39.0] events per 1,000 test
# crossings (less safe than map-limit's 8.0), efficiency 0.772; the multiplier at its bound of 3 from 400-500k;
# fresh family 11: 0.8948, 1 violation in 200 episodes (map-limit 0.8463 with 4 in 100).
# Run on to 1.2M steps (2026-12-23, seed 0): the training cost at the budget, half the test events (4 against 8 per
# 1,000 crossings), slower: DS 0.8835 against its 800k checkpoint's 0.8892, P(improvement) 0.447 [0.400, 0.495]
# (docs/lab-notes.md, section 28); 800k stays the recipe's length.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
    action_mean_init: [0.15, 0.0]
env:
  observation: following
  steering_mode: offset
  throttle_mode: acceleration-capped
  reward:
    collision: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.2
  cost_scale: 100.0
  max_multiplier: 3.0
  yield_gap: 3.0
