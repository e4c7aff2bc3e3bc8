# Imitation warm start from the scripted lane follower (behaviour cloning, then DAgger rounds;
# agents/pretrain.py), then RL from there.
pretrain:
  controller: lane-follower
  steps: 20000
  epochs: 40
  dagger_rounds: 3
  log_std: -1.5
