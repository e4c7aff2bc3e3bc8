# From scratch for DDPG, the paper's setting: the shaping of scratch.yml (PPO's rollout settings left out).
env:
  reward:
    collision: -100.0
    progress: 20.0
