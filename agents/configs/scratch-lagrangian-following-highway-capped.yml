# scratch-lagrangian-following-highway-timeout.yml with the acceleration capped at the speed the road allows looking
# ahead (throttle_mode: acceleration-capped), the steering's exploration narrowed (log std -3, as on SUMO's capped
# recipe) and the multiplier's step doubled. On SUMO the cap took TRPO from 0.8535 to 0.8690 and PPO to 0.8808
# (docs/lab-notes.md, sections 25-26); on highway-env the timeout recipe's three TRPO seeds reached 89%, 94% and 74%
# success, below the 97% target (sections 21-24).
# Tried 2026-12-22 (TRPO, seed 0): training success 61-90% a 5k-step window to 25k steps, then 11-17% (collisions,
# then time-outs) and 3% over 35-40k, its episodes at the 180-step limit: it stood; stopped at 41k steps
# (docs/lab-notes.md, section 27). Not kept.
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
    off_road: -100.0
    timeout: -100.0
    progress: 20.0
lagrangian:
  cost_limit: 0.01
  multiplier_init: 0.5
  multiplier_lr: 0.2
  cost_scale: 100.0
  max_multiplier: 3.0
