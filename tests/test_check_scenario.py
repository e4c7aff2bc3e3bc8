"""check-scenario (sumo_env.check): what it finds on networks made differently, and its one-line errors."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import sumo_env
from sumo_env.backends.sumo import RoundaboutNetwork
from sumo_env.controllers import LaneFollower
from sumo_env.scenarios import networks_dir

ROOT = Path(__file__).resolve().parents[1]
NETWORKS = networks_dir()


def _check(spec):
    return subprocess.run([sys.executable, "-m", "sumo_env.check", str(spec)], capture_output=True, text=True, timeout=60)


def test_reports_ring_entries_exits_and_routes_of_a_five_arm_two_lane_ring_far_from_the_origin():
    proc = _check("fivearm")
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert "5 nodes, 5 edges, 2 lane(s), radius 25.0 m" in out and "centre (511999" in out
    assert out.count("  entry   ") == 5 and out.count("  exit    ") == 5
    assert "20 entry->exit pairs" in out


def test_netedit_saved_network_is_found_from_its_structure():
    net_file = NETWORKS / "netedit" / "netedit.net.xml"
    assert "by Eclipse SUMO netedit" in net_file.read_text()[:300]  # saved by netedit (tools/netedit_save.py)
    proc = _check("netedit")  # a folder with the .net.xml alone: no scenario.toml, no routes
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert "4 nodes, 4 edges, 1 lane(s), radius 22.0 m" in out
    assert out.count("  entry   ") == 4 and "12 entry->exit pairs" in out


@pytest.mark.parametrize("scenario", ["roundabout", "netedit", "fivearm"])  # plain XML, netedit, 5 arms far from the origin
def test_networks_made_differently_pass_check_env_and_are_driven_through(scenario):
    from gymnasium.utils.env_checker import check_env

    env = gym.make(sumo_env.ENV_ID, scenario=scenario)
    try:
        check_env(env.unwrapped, skip_render_check=True)
        policy = LaneFollower(env.unwrapped.config)
        arrived = 0
        for seed in range(5):
            obs, _ = env.reset(seed=seed)
            done = False
            while not done:
                obs, _, terminated, truncated, info = env.step(policy.predict(obs)[0])
                done = terminated or truncated
            arrived += info["arrived"]
    finally:
        env.close()
    assert arrived >= 3


def test_errors_are_one_line(tmp_path):
    broken = tmp_path / "broken.net.xml"
    broken.write_text("<net><edge id=")
    cases = [
        (ROOT / "tests" / "data" / "no_roundabout.net.xml", "has no roundabout"),
        (broken, "does not parse"),
        (tmp_path / "missing.net.xml", "unknown scenario"),
    ]
    for spec, message in cases:
        proc = _check(spec)
        assert proc.returncode == 2 and message in proc.stderr and proc.stderr.count("\n") == 1, (spec, proc.stderr)


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda t: t.replace('"in0"', '"in 0"').replace("in0_0", "in 0_0"), "edge id 'in 0' holds a space"),
        (lambda t: t.replace('"in0"', '"in&amp;0"').replace("in0_0", "in&amp;0_0"), "edge id 'in&0' holds"),
        (lambda t: t.replace('<roundabout nodes="r0 r1 r2"', '<roundabout nodes="r0 r1 r2 zz"'), "names nodes or edges"),
        (lambda t: t.replace('edges="ring0 ring1 ring2"', 'edges="ring0 ring1 ring2 zzz"'), r"does not have \(zzz\)"),
        (lambda t: t.replace('speed="7.77" length="8.79"', 'speed="7.77" length="-5.00"', 1), "length -5.00"),
        (lambda t: t.replace('speed="7.77" length="8.79"', 'speed="-5.00" length="8.79"', 1), "speed -5.00"),
    ],
    ids=["space-in-id", "xml-special-id", "roundabout-node", "roundabout-edge", "negative-length", "negative-speed"],
)
def test_bad_ids_roundabouts_and_lanes_are_named_in_one_line(tmp_path, edit, message):
    """Each of these was a traceback (KeyError), a misleading SUMO message, or "ok" on a lane SUMO then misread."""
    text = (NETWORKS / "tiny" / "tiny.net.xml").read_text()
    edited = edit(text)
    assert edited != text
    path = tmp_path / "edited.net.xml"
    path.write_text(edited)
    proc = _check(path)
    assert proc.returncode == 2 and re.search(message, proc.stderr) and proc.stderr.count("\n") == 1, proc.stderr


def test_a_network_file_over_the_size_cap_is_refused_before_parsing(tmp_path, monkeypatch):
    from sumo_env.backends.sumo import network
    from sumo_env.errors import ScenarioError

    path = tmp_path / "big.net.xml"
    shutil.copy(NETWORKS / "tiny" / "tiny.net.xml", path)
    monkeypatch.setattr(network, "MAX_NETWORK_BYTES", path.stat().st_size - 1)
    monkeypatch.setattr(network.sumolib.net, "readNet", lambda *a, **k: pytest.fail("parsed a file over the cap"))
    with pytest.raises(ScenarioError, match="more than the"):
        RoundaboutNetwork(path)


def test_entry_without_route_to_any_exit(tmp_path):
    src = NETWORKS / "tiny"
    for f in src.glob("tiny.*.xml"):
        if not f.name.endswith(".net.xml"):
            shutil.copy(f, tmp_path)
    (tmp_path / "cut.con.xml").write_text('<connections>\n    <delete from="in0" to="ring0"/>\n</connections>\n')
    netconvert = shutil.which("netconvert") or str(Path(sys.executable).parent / "netconvert")
    cmd = [
        netconvert,
        "-n",
        "tiny.nod.xml",
        "-e",
        "tiny.edg.xml",
        "-x",
        "cut.con.xml",
        "-o",
        "cut.net.xml",
        "--no-turnarounds",
        "true",
        "--no-warnings",
        "true",
    ]
    subprocess.run(cmd, cwd=tmp_path, check=True, capture_output=True)
    proc = _check(tmp_path / "cut.net.xml")
    assert proc.returncode == 2 and "entry 'in0' has no route to any exit" in proc.stderr


def test_vehicle_type_the_sublane_model_refuses(tmp_path):
    routes = tmp_path / "mine.rou.xml"
    routes.write_text('<routes><vType id="old" laneChangeModel="LC2013"/></routes>\n')
    (tmp_path / "scenario.toml").write_text(f'network = "{NETWORKS / "tiny" / "tiny.net.xml"}"\nroutes = "mine.rou.xml"\n')
    proc = _check(tmp_path / "scenario.toml")
    assert proc.returncode == 2 and "laneChangeModel='LC2013'" in proc.stderr and "SL2015" in proc.stderr
    with pytest.raises(sumo_env.ScenarioError, match="sublane"):
        gym.make(sumo_env.ENV_ID, scenario=str(tmp_path / "scenario.toml"))


def test_user_route_file_is_used(tmp_path):
    routes = tmp_path / "mine.rou.xml"
    routes.write_text(
        '<routes><vType id="car" laneChangeModel="SL2015"/>'
        '<flow id="f" type="car" from="in1" to="out0" begin="0" end="1e9" period="4"/></routes>\n'
    )
    (tmp_path / "scenario.toml").write_text(f'network = "{NETWORKS / "tiny" / "tiny.net.xml"}"\nroutes = "mine.rou.xml"\n')
    proc = _check(tmp_path / "scenario.toml")
    assert proc.returncode == 0 and "vTypes: car" in proc.stdout
    env = gym.make(sumo_env.ENV_ID, scenario=str(tmp_path / "scenario.toml"), sensing_radius=200.0)
    try:
        obs, _ = env.reset(seed=0)
        obs, *_ = env.step(np.zeros(2, dtype=np.float32))
    finally:
        env.close()
    assert obs[1:, 0].sum() >= 1  # the user's flow is on the road


@pytest.mark.parametrize(
    "scenario, entry, speed", [("highway-v0", "road0", 20.0), ("onramp", "ramp", 7.0), ("merge-v0", "main0", 15.0)]
)
def test_sumo_corridor_scenarios_are_checked_and_driven(scenario, entry, speed):
    proc = _check(scenario)
    assert proc.returncode == 0, proc.stderr
    assert f"corridor entry {entry}:" in proc.stdout
    env = gym.make(sumo_env.ENV_ID, scenario=scenario)
    try:
        policy = LaneFollower(env.unwrapped.config, target_speed=speed)  # highway-v0: 600 m in 40 s
        obs, info = env.reset(seed=0)
        assert info["entry"] == entry
        done = False
        while not done:
            obs, _, terminated, truncated, info = env.step(policy.predict(obs)[0])
            done = terminated or truncated
    finally:
        env.close()
    assert info["arrived"], info


@pytest.mark.slow
@pytest.mark.skipif(not (shutil.which("Xvfb") and shutil.which("xdotool")), reason="needs Xvfb and xdotool")
def test_netedit_save_tool_reproduces_the_committed_network(tmp_path):
    out = tmp_path / "netedit.net.xml"
    proc = subprocess.run(
        [sys.executable, "-m", "tools.netedit_save", "--out", str(out), "--display", ":93"],
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert proc.returncode == 0, proc.stderr
    assert "by Eclipse SUMO netedit" in out.read_text()[:300]
    committed = RoundaboutNetwork(NETWORKS / "netedit" / "netedit.net.xml")
    fresh = RoundaboutNetwork(out)
    assert fresh.rings == committed.rings and fresh.od_pairs == committed.od_pairs
