# scratch-lagrangian-following-target-steer-margin-capped-fastlam.yml trained in twice the scenario's human demand
# (env.demand_scale 2; evaluate it with --demand 1 for the scenario's own traffic). The recipe's shipped driver
# collides where the traffic stands: in the queues at the entries at double demand on the roundabout (6 at-fault
# collisions in 50 episodes, 23 in 47 at triple) and on the five-arm two-lane ring (8 in 100), 13 of the 14 replayed
# the same way: stopped a metre behind a standing car, it accelerates (the following row's TTC is infinite while the ego
# stands), brakes, and closes the gap a little each time until they touch. The roundabout's own demand rarely
# makes such queues; denser training traffic shows them.
# Tried 2026-12-23 (PPO, seed 0): the early safety events (0.65 an episode) put the multiplier at its bound of 3 within
# 90k steps and the policy stood (training success 0.5% at 240k, every episode at the time limit); stopped. See
# -dense15.yml (docs/lab-notes.md, section 28).
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: [-1.0, -3.0]
    action_mean_init: [0.15, 0.0]
env:
  demand_scale: 2.0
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
