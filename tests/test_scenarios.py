"""Bad scenarios and networks: each a clear one-line error naming what and where."""

from pathlib import Path

import gymnasium as gym
import pytest

import sumo_env
from sumo_env.errors import ScenarioError
from sumo_env.scenarios import known_scenarios, load_scenario, networks_dir

DATA = Path(__file__).parent / "data"
NETWORKS = networks_dir()
TINY_NET = NETWORKS / "tiny" / "tiny.net.xml"


def _one_line(err: pytest.ExceptionInfo) -> str:
    message = str(err.value)
    assert "\n" not in message
    return message


def test_shipped_scenarios_resolve():
    assert {"roundabout", "roundabout2", "tiny"} <= set(known_scenarios())
    scenario = load_scenario("roundabout")
    assert scenario.network.is_file() and scenario.episode.max_time > 0


def test_scenario_by_network_path_and_folder(tmp_path):
    assert load_scenario(TINY_NET).network == TINY_NET
    assert load_scenario(NETWORKS / "tiny").name == "tiny"


def test_unknown_scenario_name():
    with pytest.raises(ScenarioError) as err:
        load_scenario("roundabout9")
    message = _one_line(err)
    assert "roundabout9" in message and "known:" in message and "tiny" in message


def test_unknown_scenario_through_gym_make():
    with pytest.raises(ScenarioError, match="unknown scenario 'nowhere'"):
        gym.make(sumo_env.ENV_ID, scenario="nowhere")


def test_missing_network_file(tmp_path):
    (tmp_path / "scenario.toml").write_text('network = "gone.net.xml"\n')
    with pytest.raises(ScenarioError) as err:
        gym.make(sumo_env.ENV_ID, scenario=str(tmp_path))
    assert "gone.net.xml" in _one_line(err) and "does not exist" in str(err.value)


def test_malformed_network_file(tmp_path):
    bad = tmp_path / "broken.net.xml"
    bad.write_text('<net version="1.20"><edge id="a" from="x"')
    with pytest.raises(ScenarioError) as err:
        gym.make(sumo_env.ENV_ID, scenario=str(bad))
    assert "broken.net.xml" in _one_line(err) and "does not parse" in str(err.value)


def test_xml_that_is_not_a_network(tmp_path):
    bad = tmp_path / "empty.net.xml"
    bad.write_text("<routes/>")
    with pytest.raises(ScenarioError, match="has no edges"):
        gym.make(sumo_env.ENV_ID, scenario=str(bad))


def test_network_without_roundabout():
    with pytest.raises(ScenarioError) as err:
        gym.make(sumo_env.ENV_ID, scenario=str(DATA / "no_roundabout.net.xml"))
    assert "no roundabout" in _one_line(err) and "no_roundabout.net.xml" in str(err.value)


def test_entry_with_no_route_to_requested_exit(tmp_path):
    # in1 drives *into* the ring: no route leads from entry in0 to it
    (tmp_path / "scenario.toml").write_text(f'network = "{TINY_NET}"\n[ego]\nentries = ["in0"]\nexits = ["in1"]\n')
    with pytest.raises(ScenarioError) as err:
        gym.make(sumo_env.ENV_ID, scenario=str(tmp_path / "scenario.toml"))
    message = _one_line(err)
    assert "no route from entry 'in0' to exit 'in1'" in message


def test_ego_edge_not_in_network(tmp_path):
    (tmp_path / "scenario.toml").write_text(f'network = "{TINY_NET}"\n[ego]\nentries = ["in7"]\n')
    with pytest.raises(ScenarioError, match="'in7' is not in tiny.net.xml"):
        gym.make(sumo_env.ENV_ID, scenario=str(tmp_path / "scenario.toml"))


def test_unknown_key_in_scenario_file(tmp_path):
    (tmp_path / "scenario.toml").write_text(f'network = "{TINY_NET}"\n[traffic]\nvehicles_per_hr = 3\n')
    with pytest.raises(ScenarioError) as err:
        load_scenario(tmp_path / "scenario.toml")
    assert "traffic.vehicles_per_hr" in _one_line(err)


def test_invalid_toml(tmp_path):
    (tmp_path / "scenario.toml").write_text("network = \n")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        load_scenario(tmp_path / "scenario.toml")
