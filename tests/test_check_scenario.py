"""check-scenario (sumo_env.check): what it finds on networks made differently, and its one-line errors."""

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


def test_entry_without_route_to_any_exit(tmp_path):
    src = NETWORKS / "tiny"
    for f in src.glob("tiny.*.xml"):
        if not f.name.endswith(".net.xml"):
            shutil.copy(f, tmp_path)
    (tmp_path / "cut.con.xml").write_text('<connections>\n    <delete from="in0" to="ring0"/>\n</connections>\n')
    netconvert = shutil.which("netconvert") or str(Path(sys.executable).parent / "netconvert")
    cmd = [netconvert, "-n", "tiny.nod.xml", "-e", "tiny.edg.xml", "-x", "cut.con.xml", "-o", "cut.net.xml",
           "--no-turnarounds", "true", "--no-warnings", "true"]  # fmt: skip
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
    routes.write_text('<routes><vType id="car" laneChangeModel="SL2015"/>'
                      '<flow id="f" type="car" from="in1" to="out0" begin="0" end="1e9" period="4"/></routes>\n')  # fmt: skip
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
    proc = subprocess.run([sys.executable, "-m", "tools.netedit_save", "--out", str(out), "--display", ":93"],
                          capture_output=True, text=True, timeout=180)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "by Eclipse SUMO netedit" in out.read_text()[:300]
    committed = RoundaboutNetwork(NETWORKS / "netedit" / "netedit.net.xml")
    fresh = RoundaboutNetwork(out)
    assert fresh.rings == committed.rings and fresh.od_pairs == committed.od_pairs
