import math

import numpy as np
import pytest

from sumo_env import action
from sumo_env.errors import ActionError


def test_throttle_mapping_is_piecewise_linear_from_minus_6_to_3():
    assert action.to_command(np.array([1.0, 0.0])).acceleration == 3.0
    assert action.to_command(np.array([-1.0, 0.0])).acceleration == -6.0
    assert action.to_command(np.array([0.5, 0.0])).acceleration == pytest.approx(1.5)
    assert action.to_command(np.array([-0.5, 0.0])).acceleration == pytest.approx(-3.0)


def test_positive_steering_moves_right_at_up_to_1_5_metres_per_second():
    assert action.to_command(np.array([0.0, 1.0])).lateral_speed == -1.5
    assert action.to_command(np.array([0.0, -0.5])).lateral_speed == pytest.approx(0.75)


def test_inverse_mappings_round_trip():
    for a in (-4.0, -1.0, 0.0, 2.0):
        assert action.to_command(np.array([action.throttle_for(a), 0.0])).acceleration == pytest.approx(a)
    for lat in (-1.0, 0.0, 0.7):
        assert action.to_command(np.array([0.0, action.steering_for(lat)])).lateral_speed == pytest.approx(lat)
    for lat, where in ((-1.0, 0.4), (0.0, -0.2), (0.7, 0.0)):  # the target-offset steering, from off the centre too
        sent = action.offset_command(np.array([0.0, action.offset_steering_for(lat, where, 3.2)]), where, 3.2)
        assert sent.lateral_speed == pytest.approx(lat)


@pytest.mark.parametrize("bad", [[math.nan, 0.0], [0.0, math.inf], np.array([np.nan, 0.0], dtype=np.float32)])
def test_non_finite_action_is_refused(bad):
    with pytest.raises(ActionError, match="finite"):
        action.validate(bad)


@pytest.mark.parametrize("bad", [[1.0], [1.0, 2.0, 3.0], "go", [[1.0, 2.0], [3.0, 4.0]]])
def test_wrong_shape_is_refused(bad):
    with pytest.raises(ActionError, match="shape|2 numbers"):
        action.validate(bad)


def test_out_of_range_is_clipped():
    np.testing.assert_allclose(action.validate([3.0, -7.0]), [1.0, -1.0])
    np.testing.assert_allclose(action.validate(np.array([3.0, -7.0], dtype=np.float32)), [1.0, -1.0])


def test_speed_integration_clamps():
    assert action.integrate_speed(1.0, -6.0, 0.5, 20.0) == 0.0
    assert action.integrate_speed(19.0, 3.0, 1.0, 20.0) == 20.0
    assert action.integrate_speed(5.0, 2.0, 0.5, 20.0) == pytest.approx(6.0)


def test_offset_steering_is_a_target_offset_in_lane_widths():
    # +1 = one lane width right of the centre; the move towards it has a 1 s time constant, within 1.5 m/s
    centred = action.offset_command(np.array([0.0, 0.0]), lane_offset=0.0, lane_width=3.5)
    assert centred.lateral_speed == 0.0
    assert action.offset_command(np.array([0.0, 0.0]), lane_offset=0.4, lane_width=3.5).lateral_speed == pytest.approx(-0.4)
    assert action.offset_command(np.array([0.0, 0.1]), lane_offset=0.0, lane_width=3.5).lateral_speed == pytest.approx(-0.35)
    assert action.offset_command(np.array([0.0, 1.0]), lane_offset=0.0, lane_width=3.5).lateral_speed == -1.5
    assert action.offset_command(np.array([0.5, -1.0]), lane_offset=0.0, lane_width=3.5).acceleration == pytest.approx(1.5)
