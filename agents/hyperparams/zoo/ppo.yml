# rl-baselines3-zoo hyperparameters (keyed by env id), docs/integrations.md:
#   python -m rl_zoo3.train --algo ppo --env sumo_env/Roundabout-v0 --gym-packages sumo_env \
#       --conf-file agents/hyperparams/zoo/ppo.yml
# The same values as agents/hyperparams/ppo.yml; the reward is the driving-score objective (agents.objective), as
# the paper's reward alone teaches idling. Two envs and the zoo's evaluation env share one process: the first
# takes libsumo, the others run SUMO through traci (sumo_interface="auto"); --vec-env subproc gives each its own.
sumo_env/Roundabout-v0:
  n_envs: 2
  n_timesteps: !!float 3e5
  policy: "MlpPolicy"
  n_steps: 1024
  batch_size: 64
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  learning_rate: !!float 3e-4
  policy_kwargs: "dict(net_arch=[64, 64])"
  env_wrapper:
    - agents.objective.DrivingScoreReward
