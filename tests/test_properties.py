"""Properties that are the specification, checked on generated input (Hypothesis)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from agents.ahp import INDICATORS, ahp_weights
from agents.metrics import collision_score
from sumo_env import reward
from sumo_env.config import EnvConfig, RewardConfig
from sumo_env.frame import EgoState, Frame, nearest_first
from sumo_env.observation import observation_space, observe

CONFIG = EnvConfig(scenario="tiny")
finite = st.floats(min_value=-1e4, max_value=1e4, allow_nan=False, allow_infinity=False)
angle = st.floats(min_value=-math.pi, max_value=math.pi)


@st.composite
def frames(draw):
    ego = EgoState(
        x=draw(finite),
        y=draw(finite),
        speed=draw(st.floats(0, 40)),
        heading=draw(angle),
        acceleration=draw(st.floats(-10, 10)),
        lane_offset=draw(st.floats(-5, 5)),
        lane_width=draw(st.floats(2.5, 5)),
        lane_heading_difference=draw(angle),
        route_lane_offset=draw(st.floats(-20, 20)),
        speed_limit=draw(st.floats(1, 40)),
    )
    rows = []
    for _ in range(draw(st.integers(0, 20))):
        x, y = ego.x + draw(st.floats(-60, 60)), ego.y + draw(st.floats(-60, 60))
        rows.append(
            (
                x,
                y,
                draw(st.floats(-40, 40)),
                draw(st.floats(-40, 40)),
                draw(angle),
                draw(st.floats(-5, 5)),
                math.hypot(x - ego.x, y - ego.y),
                draw(angle),
            )
        )
    rows.sort(key=nearest_first)  # as both backends hand them over
    ttc = draw(st.one_of(st.just(math.inf), st.floats(0, 100)))
    return Frame(
        time=0.0,
        ego=ego,
        neighbours=tuple(rows),
        ttc=ttc,
        collided=draw(st.booleans()),
        progress=draw(st.floats(0, 500)),
        route_length=draw(st.floats(1, 500)),
    )


@settings(max_examples=200, deadline=None)
@given(frame=frames(), coordinates=st.sampled_from(["ego", "relative", "absolute"]), extended=st.booleans())
def test_observation_rows_are_inside_the_space_and_nearest_first(frame, coordinates, extended):
    config = EnvConfig(scenario="tiny", coordinates=coordinates, observation="extended" if extended else "table1")
    obs = observe(frame, config, (0.0, 0.0))
    assert observation_space(config).contains(obs)
    first = 2 if extended else 1
    present = obs[first:, 0] > 0.5
    assert present.sum() == min(len(frame.neighbours), config.neighbours)
    assert not np.any(present[1:] & ~present[:-1])  # present rows first, absent rows (all zeros) after
    observed = frame.neighbours[: config.neighbours]
    distances = [row[6] for row in observed]
    assert distances == sorted(distances)  # the nearest are the ones observed, in order
    if len(frame.neighbours) > config.neighbours:
        assert max(distances) <= min(row[6] for row in frame.neighbours[config.neighbours :])


@settings(max_examples=300, deadline=None)
@given(frame=frames(), change=st.tuples(st.floats(0, 2), st.floats(0, 2)), vsp=st.floats(-200, 200))
def test_reward_terms_stay_in_their_documented_ranges(frame, change, vsp):
    terms = reward.rewards(frame, change, vsp, RewardConfig(), max_speed=20.0)
    assert -1.0 <= terms["lane_centering"] <= 1.0
    assert -5.0 <= terms["ttc"] <= 1.0
    assert 0.0 <= terms["efficient"] <= 1.0
    assert 0.0 <= terms["comfort"] <= 1.0
    assert 0.0 <= terms["energy"] <= 1.0
    assert terms["arrive"] in (0.0, 1.0) and terms["collision"] in (0.0, 1.0)
    if frame.collided:
        assert terms["ttc"] == -5.0


@given(steps=st.integers(1, 100_000), collisions=st.integers(0, 200), more=st.integers(1, 50))
def test_eq13_never_rises_with_more_collisions(steps, collisions, more):
    score = collision_score(collisions, steps)
    assert 0.0 <= score <= 1.0
    assert collision_score(collisions + more, steps) <= score


@settings(max_examples=100, deadline=None)
@given(
    weights=st.lists(st.floats(0.05, 1.0), min_size=5, max_size=5),
    noise=st.lists(st.floats(0.9, 1.1), min_size=10, max_size=10),
    order=st.permutations(range(5)),
)
def test_ahp_weights_follow_the_indicators_when_the_matrix_is_permuted(weights, noise, order):
    w = np.array(weights)
    a = w[:, None] / w[None, :]
    k = 0
    for i in range(5):
        for j in range(i + 1, 5):  # a slightly inconsistent, still reciprocal matrix
            a[i, j] *= noise[k]
            a[j, i] = 1 / a[i, j]
            k += 1
    try:
        base = ahp_weights(a)
    except Exception:  # noqa: BLE001 - an inconsistent draw is refused either way; the permutation must agree
        with pytest.raises(Exception):  # noqa: B017
            ahp_weights(a[np.ix_(order, order)], [INDICATORS[i] for i in order])
        return
    permuted = ahp_weights(a[np.ix_(order, order)], [INDICATORS[i] for i in order])
    for name in INDICATORS:
        assert permuted.weights[name] == pytest.approx(base.weights[name], rel=1e-6)
    assert permuted.consistency_ratio == pytest.approx(base.consistency_ratio, abs=1e-9)
