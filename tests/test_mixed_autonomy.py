"""The mixed-autonomy study: AV shares of the demand, figures split by vehicle kind, bad input in one line."""

import json

import pytest

from tools import mixed_autonomy


def test_the_study_writes_its_table_plot_and_figures_per_share(tmp_path, capsys):
    out = tmp_path / "mixed"
    code = mixed_autonomy.main(
        ["--controller", "map-limit", "--scenario", "tiny", "--shares", "0", "0.5", "1", "--seconds", "60", "--out", str(out)]
    )
    assert code == 0
    data = json.loads((out / "mixed_autonomy.json").read_text())
    rows = {row["share_target"]: row for row in data["rows"]}
    assert rows[0.0]["avs"] == 0 and rows[0.0]["share_reached"] == 0 and rows[0.0]["av_trips"] == 0
    assert rows[1.0]["share_reached"] == 1.0 and rows[1.0]["human_trips"] == 0
    assert 0 < rows[0.5]["share_reached"] < 1 and rows[0.5]["avs"] >= 1
    assert all(row["throughput_per_hour"] > 0 and row["vehicle_km"] > 0 for row in rows.values())
    assert (out / "mixed_autonomy.png").stat().st_size > 0 and "| AV share" in (out / "mixed_autonomy.md").read_text()


@pytest.mark.parametrize(
    "args, message",
    [
        (["--controller", "map-limit", "--shares", "1.5"], "--shares"),
        (["--controller", "map-limit", "--seconds", "0"], "--seconds"),
        (["--controller", "speed-limit"], "privileged"),
        (["--controller", "nobody"], "unknown controller"),
        ([], "a model"),
    ],
)
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys, args, message):
    out = tmp_path / "mixed"
    assert mixed_autonomy.main([*args, "--scenario", "tiny", "--out", str(out)]) != 0
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err
    assert not out.exists()


def test_avs_are_sized_to_the_share_of_the_demand():
    assert mixed_autonomy.avs_for(0.0, 1200, 27) == 0
    assert mixed_autonomy.avs_for(0.01, 1200, 27) == 1  # any share > 0 has an AV
    assert mixed_autonomy.avs_for(1.0, 1200, 27) == 9
