"""Recorded episodes: the env must replay them exactly (same seed, same actions, same episode).

The fixtures in ``tests/data/episodes/`` were recorded with this file's :func:`record`
(``python tests/test_regression.py``) on the code they guard. A change that is meant to
alter what the env produces (a fidelity fix, a new reward term) re-records them in the
same commit and says why; any other change must leave them untouched.
"""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import sumo_env
from sumo_env.controllers import LaneFollower

FIXTURES = Path(__file__).parent / "data" / "episodes"
INFO_KEYS = ("ttc", "speed", "progress", "time", "lane_offset", "acceleration", "vsp")
#: (backend, scenario, seed, driver): a full lane-follower episode and 60 steps of seeded random actions.
CASES = [
    ("sumo", "roundabout", 7, "lane-follower"),
    ("sumo", "roundabout", 8, "random"),
    ("highway", "roundabout", 7, "lane-follower"),
    ("highway", "roundabout", 8, "random"),
]


def _name(backend: str, scenario: str, seed: int, driver: str) -> str:
    return f"{backend}-{scenario}-s{seed}-{driver}.npz"


def record(backend: str, scenario: str, seed: int, driver: str) -> dict[str, np.ndarray]:
    env = gym.make(sumo_env.ENV_ID, backend=backend, scenario=scenario)
    try:
        follower = LaneFollower(env.unwrapped.config)
        actions_rng = np.random.default_rng(seed)
        obs, info = env.reset(seed=seed)
        observations, rewards, flags, infos = [obs], [], [], []
        for _ in range(400 if driver == "lane-follower" else 60):
            if driver == "lane-follower":
                action = follower.predict(obs)[0]
            else:
                action = actions_rng.uniform(-1, 1, 2).astype(np.float32)
            obs, reward, terminated, truncated, info = env.step(action)
            observations.append(obs)
            rewards.append(reward)
            flags.append((terminated, truncated))
            infos.append([float(info[k]) for k in INFO_KEYS])
            if terminated or truncated:
                break
    finally:
        env.close()
    return {
        "observations": np.array(observations),
        "rewards": np.array(rewards),
        "flags": np.array(flags),
        "infos": np.array(infos),
        "route": np.array([str(x) for x in (info.get("entry", ""),)]),
    }


@pytest.mark.parametrize("backend, scenario, seed, driver", CASES)
def test_recorded_episode_replays(backend, scenario, seed, driver):
    expected = np.load(FIXTURES / _name(backend, scenario, seed, driver))
    got = record(backend, scenario, seed, driver)
    assert got["observations"].shape == expected["observations"].shape
    np.testing.assert_array_equal(got["flags"], expected["flags"])
    for key in ("observations", "rewards", "infos"):
        np.testing.assert_allclose(got[key], expected[key], rtol=1e-6, atol=1e-6, err_msg=key)


if __name__ == "__main__":
    for case in CASES:
        data = record(*case)
        np.savez_compressed(FIXTURES / _name(*case), **data)
        print(_name(*case), len(data["rewards"]), "steps")
