# Imitation warm start (agents/configs/bc.yml), then RL fine-tuning that keeps the clone's safety:
# a collision costs -200 instead of -20 and the policy moves slower (learning rate 1e-4).
# Why: with bc.yml alone, 300k steps of PPO/TRPO made the clone faster but it collided again
# (84-92% success, collision score 0). With a -0.8 offset per step, a manoeuvre that saves 10
# steps pays +2 against a crash costing about -48 in all: worth a 4% crash risk to the agent.
# At -200 the break-even risk is below 1%.
hyperparams:
  learning_rate: 1.0e-4
env:
  reward:
    collision: -200.0
pretrain:
  controller: lane-follower
  steps: 20000
  epochs: 40
  dagger_rounds: 3
  log_std: -1.5
