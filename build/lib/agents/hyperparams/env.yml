# Env options every training run starts from ("default", then the scenario's section, then the
# "env" section of --config). Evaluation always scores with the paper's indicators, whatever the
# training reward was.
#
# Why training does not default to the paper's reward: its step rewards are all positive and an
# episode ends on arrival, so an agent collects more by idling until the time limit than by
# reaching its exit. Measured here (PPO, 40k steps, SUMO roundabout): with the paper's reward the
# mean episode length grew to the 180-step time limit and the success rate of training episodes
# fell to 5-10%. With the shaping below, idling costs (-0.05 a step), a crash (-20) costs more than a time-out, arriving
# (+20) pays most, and driving faster shortens the penalty, so the orderings the paper intends hold.
# Train on the paper's reward itself with: --config agents/configs/paper-reward.yml
default:
  reward:
    offset: -0.8
    collision: -20.0
    arrive: 20.0
