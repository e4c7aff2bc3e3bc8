# finetune-gap-anneal-floor-lam10-init3-margin4-steeranchor.yml with one actor network per action dimension
# (`policy_kwargs.split_actions`: a 64 x 64 network for the throttle and another for the steering, in place of one
# 64 x 64 network for both). With the shared network, the steering's anchor kept the lane's centre and comfort but the
# driver slowed and one seed of three collapsed; one reading was that the steering's cloning steps also move the
# hidden layers the throttle's mean reads. Split, they cannot: the throttle learns as under margin4 and the steering
# stays on the clone. Only that line differs from -steeranchor (the clone is another network, so it is trained anew).
base: finetune-gap-anneal-floor-lam10-init3-margin4-steeranchor
hyperparams:
  policy_kwargs:
    split_actions: true
