# scratch-lagrangian-following-target-steer-margin-capped-fastlam-dense.yml at 1.5 times the scenario's demand: at
# twice it the early safety events (0.65 an episode) put the multiplier at its bound within 90k steps and the policy
# stood (training success 0.5% at 240k). Evaluate with --demand 1 for the scenario's own traffic.
# Tried 2026-12-23 (PPO, seeds 0-2, 800k, 2,263-3,341 s): at the scenario's demand DS 0.8738 [0.8591, 0.8885], 99.5%
# success, 7 at-fault collisions and 17 violations in 1,500 episodes (BH's recipe: 0.8764); fivearm 90-92%, roundabout2
# 92-95%, netedit 97-99%, twice the demand 90-96% (BH's seed 0 and the shipped model, trained at the scenario's demand:
# 85-89%, 91-93%, 99-100%, 84%); on a fresh family (13) fivearm 88-90%, level with them, roundabout2 99-100% (they
# 97%; docs/lab-notes.md, section 28).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
    action_mean_init: [0.15, 0.0]
env:
  demand_scale: 1.5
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
