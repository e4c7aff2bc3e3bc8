"""Table I features on hand-made frames."""

import math

import numpy as np
import pytest

from sumo_env.config import EnvConfig
from sumo_env.frame import EgoState, Frame
from sumo_env.observation import FEATURES, observation_space, observe


def _ego(**kw):
    values = dict(
        x=110.0,
        y=10.0,
        speed=10.0,
        heading=math.pi / 2,
        acceleration=0.0,
        lane_offset=0.5,
        lane_width=3.5,
        lane_heading_difference=0.1,
        route_lane_offset=0.5,
        speed_limit=10.0,
    )
    values.update(kw)
    return EgoState(**values)


def test_shape_space_and_absent_rows():
    config = EnvConfig(neighbours=3)
    obs = observe(Frame(time=0.0, ego=_ego()), config, (100.0, 0.0))
    assert obs.shape == (4, len(FEATURES)) and obs.dtype == np.float32
    assert observation_space(config).contains(obs)
    assert obs[0, 0] == 1.0
    assert np.all(obs[1:] == 0.0)


def test_ego_row_scaling():
    config = EnvConfig(neighbours=0, position_scale=100.0, speed_scale=20.0, coordinates="relative")
    obs = observe(Frame(time=0.0, ego=_ego()), config, (100.0, 0.0))
    np.testing.assert_allclose(
        obs[0], [1.0, 0.1, 0.1, 0.0, 0.5, 0.1 / math.pi, 0.5 / 3.5], atol=1e-6
    )  # heading north: vx = 0, vy = 10 m/s


def test_ego_coordinates_rotate_neighbours_into_heading():
    # ego heading north at (110, 10); a car 20 m further north, same velocity -> dead ahead, no relative speed
    neighbour = (110.0, 30.0, 0.0, 10.0, 0.0, -0.7, 20.0)
    config = EnvConfig(neighbours=1, position_scale=100.0, speed_scale=20.0, coordinates="ego")
    obs = observe(Frame(time=0.0, ego=_ego(), neighbours=(neighbour,)), config, (100.0, 0.0))
    np.testing.assert_allclose(obs[1], [1.0, 0.2, 0.0, 0.0, 0.0, 0.0, -0.2], atol=1e-6)
    # in ego coordinates the ego row's velocity is (along, across) the lane
    np.testing.assert_allclose(obs[0, 3:5], [0.5, 10.0 * math.tan(0.1) / 20.0], atol=1e-6)


def test_left_of_ego_is_positive_y_in_ego_coordinates():
    neighbour = (100.0, 10.0, 0.0, 0.0, 0.0, 0.0, 10.0)  # 10 m west of a north-bound ego = its left
    config = EnvConfig(neighbours=1, position_scale=100.0, coordinates="ego")
    obs = observe(Frame(time=0.0, ego=_ego(), neighbours=(neighbour,)), config, (0.0, 0.0))
    assert obs[1, 1] == pytest.approx(0.0, abs=1e-6) and obs[1, 2] == pytest.approx(0.1)


def test_absolute_coordinates_use_reference_point():
    neighbour = (150.0, -20.0, 3.0, 4.0, 0.0, 0.0, 50.0)
    config = EnvConfig(neighbours=1, position_scale=100.0, speed_scale=20.0, coordinates="absolute")
    obs = observe(Frame(time=0.0, ego=_ego(), neighbours=(neighbour,)), config, (100.0, 0.0))
    np.testing.assert_allclose(obs[1, 1:5], [0.5, -0.2, 0.15, 0.2], atol=1e-6)


def test_values_are_clipped_into_the_space():
    config = EnvConfig(neighbours=1, position_scale=10.0, speed_scale=1.0)
    far = (1000.0, 1000.0, 50.0, -50.0, 4.0, 9.0, 1400.0)
    obs = observe(Frame(time=0.0, ego=_ego(route_lane_offset=20.0), neighbours=(far,)), config, (0.0, 0.0))
    assert observation_space(config).contains(obs)
    assert obs[0, 6] == 1.0


def test_only_the_nearest_n_are_observed():
    rows = tuple((110.0 + d, 10.0, 0.0, 0.0, 0.0, 0.0, d) for d in (5.0, 10.0, 15.0))
    config = EnvConfig(neighbours=2, coordinates="relative", position_scale=100.0)
    obs = observe(Frame(time=0.0, ego=_ego(), neighbours=rows), config, (0.0, 0.0))
    np.testing.assert_allclose(obs[1:, 1], [0.05, 0.10], atol=1e-6)


def test_leader_is_the_nearest_vehicle_ahead_in_the_lane_in_the_ego_frame():
    from sumo_env.frame import leader

    ego = _ego(x=0.0, y=0.0, heading=math.pi / 2, lane_width=3.5)  # driving north
    rows = (
        (0.0, 30.0, 0.0, 8.0, 0.0, 0.0, 30.0),  # 30 m ahead in lane, 8 m/s north
        (0.0, 12.0, 0.0, 6.0, 0.0, 0.0, 12.0),  # 12 m ahead: the leader
        (3.5, 8.0, 0.0, 9.0, 0.0, 0.0, 8.6),  # next lane (3.5 m to the right)
        (0.0, -6.0, 0.0, 9.0, 0.0, 0.0, 6.0),  # behind
        (0.0, 9.0, 0.0, -8.0, 0.0, 0.0, 9.0),  # oncoming, nearer: not a leader
    )
    gap, speed = leader(Frame(time=0.0, ego=ego, neighbours=rows))
    assert gap == pytest.approx(12.0 - 5.0) and speed == pytest.approx(6.0)
    assert leader(Frame(time=0.0, ego=ego, neighbours=rows[2:])) is None


def test_extended_observation_adds_a_context_row_by_hand():
    config = EnvConfig(neighbours=2, observation="extended", position_scale=100.0, speed_scale=20.0)
    ego = _ego(x=0.0, y=0.0, heading=0.0, speed=10.0, speed_limit=13.89, next_speed_limit=8.33, lane_end_distance=40.0)
    ahead = (15.0, 0.0, 4.0, 0.0, 0.0, 0.0, 15.0, 0.0)  # in the path, 10 m bumper gap, closing at 6 m/s
    frame = Frame(time=0.0, ego=ego, neighbours=(ahead,), progress=30.0, route_length=120.0)
    obs = observe(frame, config, (0.0, 0.0))
    assert obs.shape == (4, 7) and observation_space(config).shape == (4, 7)
    np.testing.assert_allclose(obs[1], [1.0, 13.89 / 20, 8.33 / 20, 40.0 / 100, (10.0 / 6.0) / 10.0, 0.25, 0.0], atol=1e-6)
    assert obs[2, 0] == 1.0 and obs[2, 1] == pytest.approx(0.15)  # the neighbour rows follow
    assert observation_space(config).contains(obs)


def test_unknown_observation_is_refused():
    from sumo_env.errors import ConfigError

    with pytest.raises(ConfigError, match="observation must be one of"):
        EnvConfig(observation="lidar")


def test_conflict_observation_adds_the_next_give_way_point_by_hand():
    config = EnvConfig(neighbours=2, observation="conflict", position_scale=100.0, speed_scale=20.0)
    ego = _ego(x=0.0, y=0.0, heading=0.0, speed=5.0, lane_end_distance=12.0)
    far = Frame(time=0.0, ego=ego)
    obs = observe(far, config, (0.0, 0.0))
    assert obs.shape == (5, 7) and observation_space(config).shape == (5, 7)
    np.testing.assert_allclose(obs[2], [1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0])  # no give-way link near
    near = Frame(time=0.0, ego=ego, yield_distance=20.0, yield_gap=3.0)
    # the ego needs 20 m / 5 m/s = 4 s, the priority car 3 s: it comes 1 s before the ego
    np.testing.assert_allclose(observe(near, config, (0.0, 0.0))[2], [1.0, 1.0, 0.2, 0.3, 0.4, -0.1, 0.0], atol=1e-6)
    clear = Frame(time=0.0, ego=ego._replace(speed=0.0), yield_distance=20.0)  # waiting, nobody coming
    np.testing.assert_allclose(observe(clear, config, (0.0, 0.0))[2], [1.0, 1.0, 0.2, 1.0, 1.0, 1.0, 0.0], atol=1e-6)
    extended = observe(near, EnvConfig(neighbours=2, observation="extended", position_scale=100.0, speed_scale=20.0), (0.0, 0.0))
    np.testing.assert_array_equal(obs[:2], extended[:2])  # the rows before it are the extended observation's
    assert observation_space(config).contains(observe(near, config, (0.0, 0.0)))


def test_following_observation_adds_the_frames_ttc_and_its_urgency():
    from sumo_env.frame import path_ttc

    config = EnvConfig(neighbours=2, observation="following", position_scale=100.0, speed_scale=20.0)
    conflict = EnvConfig(neighbours=2, observation="conflict", position_scale=100.0, speed_scale=20.0)
    # a ring of 20 m radius: the ego at angle 0 driving anticlockwise, a slower car 10 m ahead along the curve
    radius, arc = 20.0, 10.0
    ego = _ego(x=radius, y=0.0, heading=math.pi / 2, speed=10.0)
    phi = arc / radius
    ahead = (radius * math.cos(phi), radius * math.sin(phi), -6.0 * math.sin(phi), 6.0 * math.cos(phi), 0.0, 0.0, arc)
    ahead = (*ahead, math.pi / 2 + phi)
    assert path_ttc(ego, (ahead,)) == math.inf  # the straight corridor misses it: 2.4 m off the tangent
    frame = Frame(time=0.0, ego=ego, neighbours=(ahead,), ttc=(arc - 5.0) / 4.0)  # the backend's, along the lane
    obs = observe(frame, config, (0.0, 0.0))
    assert obs.shape == (6, 7) and observation_space(config).shape == (6, 7)
    np.testing.assert_allclose(obs[3], [1.0, 0.125, 0.8, 0.0, 0.0, 0.0, 0.0], atol=1e-6)  # TTC 1.25 s
    assert obs[1][4] == 1.0  # the extended row's path TTC: none
    np.testing.assert_array_equal(obs[:3], observe(frame, conflict, (0.0, 0.0))[:3])  # the rows before are conflict's
    np.testing.assert_array_equal(obs[4:], observe(frame, conflict, (0.0, 0.0))[3:])  # and so are the neighbours
    close = observe(Frame(time=0.0, ego=ego, neighbours=(ahead,), ttc=0.4), config, (0.0, 0.0))
    np.testing.assert_allclose(close[3][:3], [1.0, 0.04, 1.0], atol=1e-6)  # urgency saturates at a second or less
    clear = observe(Frame(time=0.0, ego=ego), config, (0.0, 0.0))
    np.testing.assert_allclose(clear[3], [1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    assert observation_space(config).contains(obs)


def test_following_gap_observation_reads_the_leaders_gap_while_the_ego_stands():
    from sumo_env.observation import GAP_SCALE

    config = EnvConfig(neighbours=2, observation="following-gap", position_scale=100.0, speed_scale=20.0)
    following = EnvConfig(neighbours=2, observation="following", position_scale=100.0, speed_scale=20.0)
    # a queue: the ego stands a metre behind a standing car, so no TTC (nothing closes in)
    queue = Frame(time=0.0, ego=_ego(speed=0.0), leader_gap=1.0, leader_closing=0.0)
    clear = Frame(time=0.0, ego=_ego(speed=0.0))
    q, c = observe(queue, config, (0.0, 0.0)), observe(clear, config, (0.0, 0.0))
    np.testing.assert_allclose(q[3], [1.0, 1.0, 0.0, 1.0 / GAP_SCALE, 0.0, 0.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(c[3], [1.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0])  # no leader: the gap reads 1
    # the "following" observation cannot tell the two apart: that is what the gap columns add
    np.testing.assert_array_equal(observe(queue, following, (0.0, 0.0)), observe(clear, following, (0.0, 0.0)))
    np.testing.assert_array_equal(np.delete(q, 3, axis=0), np.delete(observe(queue, following, (0.0, 0.0)), 3, axis=0))
    closing = observe(Frame(time=0.0, ego=_ego(speed=10.0), ttc=2.5, leader_gap=10.0, leader_closing=4.0), config, (0.0, 0.0))
    np.testing.assert_allclose(closing[3], [1.0, 0.25, 0.4, 10.0 / GAP_SCALE, 0.2, 0.0, 0.0], atol=1e-6)
    far = observe(Frame(time=0.0, ego=_ego(), leader_gap=55.0, leader_closing=-30.0), config, (0.0, 0.0))
    assert far[3][3] == 1.0 and far[3][4] == -1.0  # clipped into the space
    assert observation_space(config).contains(q) and observation_space(config).contains(far)
