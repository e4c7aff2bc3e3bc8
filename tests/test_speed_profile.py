"""tools.speed_profile: a driver's speed, limit and efficiency binned by route share."""

from __future__ import annotations

import math

import pytest

from sumo_env.errors import ConfigError
from tools import speed_profile


def test_profile_bins_every_step_and_matches_the_episode_efficiency(tmp_path, capsys):
    """A scripted driver on the tiny network: each step lands in one bin, the bins' weighted efficiency is the mean."""
    result = speed_profile.profile("lf", "controller:lane-follower", 3, "validation", 0, 5, scenario="tiny")
    assert result.episodes == 3
    rows = result.rows()
    assert [r["share"] for r in rows] == [0.0, 0.2, 0.4, 0.6, 0.8]
    steps = sum(len(cell) for cell in result.steps)
    assert math.isclose(sum(r["steps"] for r in rows) * 3, steps)
    weighted = sum(r["efficiency"] * len(cell) for r, cell in zip(rows, result.steps, strict=True) if cell) / steps
    assert math.isclose(weighted, result.efficiency(), rel_tol=1e-9)
    assert all(0.0 <= r["efficiency"] <= 1.0 for r in rows if not math.isnan(r["efficiency"]))
    argv = ["lf=controller:lane-follower", "--scenario", "tiny", "--episodes", "2", "--bins", "4"]
    assert speed_profile.main([*argv, "--out", str(tmp_path / "p.png")]) == 0
    out = capsys.readouterr().out
    assert "| lf | 0.75 |" in out and (tmp_path / "p.png").stat().st_size > 0


@pytest.mark.parametrize(
    "argv, message",
    [
        (["nolabel"], "expected LABEL=RUN_DIR"),
        (["x=controller:nobody"], "unknown controller"),
        (["x=controller:map-limit", "--episodes", "0"], "--episodes must be in"),
        (["x=controller:map-limit", "--bins", "1000"], "--bins must be in"),
    ],
)
def test_bad_input_is_one_line(argv, message, capsys):
    assert speed_profile.main(argv) != 0
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_parse_driver_refuses_an_empty_spec():
    with pytest.raises(ConfigError):
        speed_profile.parse_driver("label=")


def test_a_scripted_driver_profiles_on_the_highway_backend_too():
    result = speed_profile.profile("lf", "controller:lane-follower", 1, "validation", 0, 4, backend="highway")
    assert result.episodes == 1 and sum(len(cell) for cell in result.steps) > 0


def test_summary_counts_the_speeding_steps_and_the_changes_within_episodes():
    """The per-driver figures: a step over its limit (beyond the tolerance) counts, one within it does not; the
    action changes skip each episode's first step, so a driver gets steps - episodes of them."""
    p = speed_profile.Profile("x", bins=2)
    p.add(0.1, 10.0, 10.0 + speed_profile.OVER_LIMIT_TOLERANCE / 2, 1.0)  # within the tolerance: not over
    p.add(0.6, 12.0, 10.0, 0.8)
    p.changes += [(0.5, 0.0), (0.1, 0.2)]
    p.comfort += [0.9, 1.0]
    s = p.summary()
    assert s["over_limit"] == 0.5 and math.isclose(s["efficiency"], 0.9)
    assert math.isclose(s["throttle_change"], 0.3) and math.isclose(s["steering_change"], 0.1)
    assert math.isclose(s["comfort"], 0.95)
    empty = speed_profile.Profile("y", bins=2).summary()
    assert all(math.isnan(v) for v in empty.values())

    result = speed_profile.profile("lf", "controller:lane-follower", 3, "validation", 0, 5, scenario="tiny")
    steps = sum(len(cell) for cell in result.steps)
    assert len(result.changes) == steps - result.episodes and len(result.comfort) == steps
    s = result.summary()
    assert 0.0 <= s["over_limit"] <= 1.0 and 0.0 <= s["comfort"] <= 1.0
    assert all(0.0 <= c <= 2.0 for pair in result.changes for c in pair)
    assert "| lf | 3 |" in speed_profile.markdown([result])
