# scratch-lagrangian-following-gap-highway-margin.yml with the steering's exploration narrowed to the SUMO recipe's
# (log std -3.0, std 0.05; the throttle's stays at -1.5, std 0.22). That config's seed 0 reached 97% success on
# highway family 0 and lost the driving score to the tuned lane follower on lane-centering (0.819 against 0.962:
# a fifth of its time off the lane's centre) and pace; on SUMO the narrow steering was what held a target-offset
# steering at the centre (docs/lab-notes.md, sections 21 and 35). Only that line differs.
# Tried 2026-12-25 (TRPO, seed 0, stopped at 72k steps): training success 0.54-0.72 over its last 400 episodes, under
# CD seed 0's at the same steps; not tested. Not kept (docs/lab-notes.md, section 35).
base: scratch-lagrangian-following-gap-highway-margin
hyperparams:
  policy_kwargs:
    log_std_init: [-1.5, -3.0]
