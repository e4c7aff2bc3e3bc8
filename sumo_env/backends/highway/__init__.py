"""highway-env backend: the same frames as the SUMO backend, from highway-env's road and vehicles.

Only this package imports ``highway_env``. It builds highway-env's own road networks
(roundabout, highway, merge), fills them with highway-env IDM vehicles, and drives the
ego as a highway-env kinematic ``Vehicle`` (bicycle model). It never calls highway-env's
``step``: neither its pandas-based Kinematics observation nor its rewards (which crash
with ``ContinuousAction`` in highway-env 1.12.1) are used.

**Coordinates.** highway-env's y axis points down (screen coordinates), so every
position, heading and lateral quantity is mirrored (``y -> -y``) into the world
coordinates of the frames: headings counter-clockwise from +x, lateral offsets positive to the left, traffic
on the roundabout turning counter-clockwise, exactly as on SUMO.

**Action semantics** (:mod:`sumo_env.action`): ``Command.lateral_speed`` is a lateral
speed relative to the ego's route lane. A small controller turns it into a steering
angle: it aims the course (the direction of travel: heading plus the bicycle model's
slip angle, asin(curvature * L / 2) on the lane's curve) at
``lane heading + asin(lateral speed / speed)``, asks for the lane's curvature times the
speed plus the heading error over 0.3 s as yaw rate, and inverts the bicycle model for
the steering angle. lane_heading_difference is the course relative to
the lane, as on SUMO (atan2(lateral speed, speed)). ``steering_mode="angle"``
restores highway-env's native semantics (steering = wheel angle, +1 = pi/4 to the right).

**Scenarios** are the shipped ones with a ``[highway]`` table in their ``scenario.toml``
(:class:`~sumo_env.scenarios.HighwayConfig`): which of highway-env's roads to build, its
entries, exits, the ego's start and goal, and speed limits. A scenario without one is a
one-line :class:`~sumo_env.errors.ScenarioError` on this backend.

Modules: ``road`` (highway-env's roads, a bounding-box lane index and a road whose collision check and
lane coordinates cost less, with the same results to the last bit), ``traffic`` (human
demand), ``route`` (the ego's route and where it is on it), ``control`` (the lateral
controller, a pure function), ``render`` (highway-env's renderer), ``backend`` (the
:class:`HighwayBackend` that ties them together).

Human traffic: IDM/MOBIL vehicles enter at every entry with exponential headways at the
SUMO scenario's volume (veh/h per entry->exit pair), are removed at their exit, and a
warm-up fills the road before the ego enters. Resets restore a deep copy of a warmed-up
road from the state pool both backends share (:mod:`sumo_env.backends.pool`).

**TTC**: the leader on the ego's route lane (gap over closing speed) and, for the other
vehicles nearby, the time of closest approach at constant velocities when the predicted
miss distance is under a vehicle width (the counterpart of SUMO's junction foes).
"""

from sumo_env.backends.highway.backend import HighwayBackend

__all__ = ["HighwayBackend"]
