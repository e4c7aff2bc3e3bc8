"""tools.transfer: the transfer table and the cross-simulator matrix."""

import json

import pytest
from helpers import small_ppo

from agents import train
from tools import transfer


@pytest.mark.slow
def test_transfer_table_and_cross_simulator_matrix(tmp_path):
    run = tmp_path / "rb"
    assert (
        train.main(
            [
                "--algo",
                "ppo",
                "--scenario",
                "roundabout",
                "--total-timesteps",
                "64",
                "--out",
                str(run),
                "--config",
                str(small_ppo(tmp_path)),
                "--no-progress",
            ]
        )
        == 0
    )
    out = tmp_path / "transfer"
    assert transfer.main([str(run), "--episodes", "1", "--no-baseline", "--out", str(out)]) == 0
    text = (out / "transfer.md").read_text()
    assert text.count("| PPO (SUMO-trained) |") == 6 + 1  # six scenario x simulator rows, one matrix row
    for scenario in ("roundabout", "highway-v0", "merge-v0"):
        assert f"| {scenario} | SUMO |" in text and f"| {scenario} | highway-env |" in text
    assert (out / "transfer.png").is_file() and (out / "distributions.png").is_file()
    cells = json.loads((out / "transfer.json").read_text())["PPO (SUMO-trained)"]
    assert set(cells) == {f"{s}/{b}" for s in ("roundabout", "highway-v0", "merge-v0") for b in ("sumo", "highway")}
    assert all("behaviour" in cell for cell in cells.values())
    assert transfer.main([str(tmp_path / "nowhere")]) == 2
