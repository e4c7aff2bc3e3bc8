# From scratch, the paper's setting (Table I observation, no imitation, no safety layer, the shaping of
# scratch.yml), with less exploration noise: the policy's initial std exp(-1) = 0.37 instead of SB3's 1.0, which on a
# [-1, 1] throttle brakes and accelerates at random so often that training episodes crash for noise, not for choice.
hyperparams:
  n_steps: 2048
  batch_size: 128
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
env:
  reward:
    collision: -100.0
    progress: 20.0
