"""The committed networks are what their plain-XML sources build to, and have what the task needs."""

import subprocess
import sys
from pathlib import Path

import pytest

from sumo_env.backends.sumo import RoundaboutNetwork
from sumo_env.scenarios import networks_dir

ROOT = Path(__file__).resolve().parents[1]
NETWORKS = networks_dir()


def test_rebuilding_reproduces_committed_networks():
    proc = subprocess.run([sys.executable, "-m", "tools.build_networks", "--check"], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stdout + proc.stderr


@pytest.mark.parametrize("name, arms, lanes", [("roundabout", 4, 1), ("roundabout2", 4, 2), ("tiny", 3, 1)])
def test_structure_found_without_edge_names(name, arms, lanes):
    net = RoundaboutNetwork(NETWORKS / name / f"{name}.net.xml")
    (ring,) = net.rings
    assert len(ring.entries) == arms and len(ring.exits) == arms
    assert ring.lanes == lanes
    assert len(net.od_pairs) == arms * (arms - 1)
    assert abs(ring.centre[0]) < 1 and abs(ring.centre[1]) < 1  # the sources centre every ring on the origin
