"""Many automated vehicles in one SUMO simulation: the slots' episodes, the VecEnv face, training with --egos."""

import json

import numpy as np
import pytest
from helpers import small_ppo, train_run

from agents import train
from agents.slots import SlotVecEnv, sent_action
from agents.vecenv import with_parallel_rollouts
from sumo_env.errors import ConfigError, UsageError
from sumo_env.multi import MultiEgoSim, check_egos

THROTTLE = np.array([0.6, 0.0], dtype=np.float32)


@pytest.mark.parametrize("bad", [0, -2, 2.5, True, "3", None])
def test_egos_must_be_a_whole_number_of_vehicles(bad):
    with pytest.raises(ConfigError, match="egos must be") as err:
        check_egos(bad)
    assert "\n" not in str(err.value)


def test_more_egos_than_the_entries_hold_is_refused_naming_the_limit():
    with pytest.raises(ConfigError, match=r"at most \d+"):
        MultiEgoSim(1000, scenario="tiny")
    with pytest.raises(ConfigError, match="sumo backend"):
        MultiEgoSim(2, backend="highway")


def _run(sim: MultiEgoSim, steps: int, seed: int) -> list:
    """(slot, obs, reward, terminated, truncated) of every step, and (slot, obs) of every start."""
    rng = np.random.default_rng(seed)
    log = [("start", i, s.obs) for i, s in sim.reset(seed=seed).items()]
    for _ in range(steps):
        actions = {i: np.array([rng.uniform(-0.2, 1.0), rng.uniform(-0.2, 0.2)], dtype=np.float32) for i in sim.running}
        done, started = sim.step(actions)
        log += [("step", i, s.obs, s.reward, s.terminated, s.truncated) for i, s in done.items()]
        log += [("start", i, s.obs) for i, s in started.items()]
    return log


def test_four_slots_replay_the_same_transitions_from_the_same_seed_and_episodes_come_and_go():
    with MultiEgoSim(4, scenario="tiny") as sim:
        first = _run(sim, 150, seed=11)
        again = _run(sim, 150, seed=11)
        other = _run(sim, 150, seed=12)
    assert len(first) == len(again)
    for a, b in zip(first, again, strict=True):
        assert a[:2] == b[:2] and all(np.array_equal(x, y) for x, y in zip(a[2:], b[2:], strict=True))
    assert any(not np.array_equal(a[2], b[2]) for a, b in zip(first, other, strict=False))
    ends = [e for e in first if e[0] == "step" and (e[4] or e[5])]
    starts = [e for e in first if e[0] == "start"]
    assert len(ends) >= 4 and len(starts) >= 4 + len(ends) - 4  # every slot that ended got a new vehicle (or waits)
    for i in range(4):  # a slot never acts between its episode's end and its next start
        events = [e for e in first if e[1] == i]
        for before, after in zip(events, events[1:], strict=False):
            if before[0] == "step" and (before[4] or before[5]):
                assert after[0] == "start"


def test_a_finished_vehicle_leaves_the_road_and_its_slot_gets_a_new_one():
    with MultiEgoSim(2, scenario="tiny") as sim:
        sim.reset(seed=3)
        gone = []
        for _ in range(200):
            ids = [slot.vid for slot in sim.slots]
            done, _started = sim.step(dict.fromkeys(sim.running, THROTTLE))
            gone += [ids[i] for i, s in done.items() if s.terminated or s.truncated]
            if len(gone) >= 2:
                break
        road = set(sim.backend._sim.vehicle.getIDList())
        assert gone and not road & set(gone)
        assert all(slot.vid not in gone for slot in sim.slots)  # new ids
        if sim.running:
            with pytest.raises(UsageError, match="no action"):
                sim.step({})


def test_slot_vec_env_keeps_subproc_vec_envs_contract_and_marks_idle_rows():
    venv = SlotVecEnv(3, "tiny")
    try:
        venv.seed(4)
        obs = venv.reset()
        assert obs.shape == (3, *venv.observation_space.shape) and len(venv.reset_infos) == 3
        seen_done = seen_idle = False
        for _ in range(200):
            obs, rewards, dones, infos = venv.step(np.tile(THROTTLE, (3, 1)))
            for i in range(3):
                if dones[i]:
                    seen_done = True
                    assert "terminal_observation" in infos[i] and "TimeLimit.truncated" in infos[i]
                if infos[i].get("idle"):
                    seen_idle = True
                    assert rewards[i] == 0 and not dones[i]
        assert seen_done and seen_idle
    finally:
        venv.close()


def test_collected_rollouts_leave_idle_steps_out_and_each_column_is_one_slots_steps_in_order():
    from stable_baselines3 import PPO

    venv = SlotVecEnv(3, "tiny")
    try:
        venv.seed(2)
        model = with_parallel_rollouts(PPO)("MlpPolicy", venv, n_steps=64, batch_size=64, seed=0, device="cpu")
        model._last_obs = venv.reset()
        for _ in range(3):
            start = model._last_obs.copy()
            chosen = venv.collect(model.policy, 64)
            replay = list(reversed(venv._replay))
            venv.end_replay()
            assert chosen["observations"].shape[:2] == (64, 3)
            np.testing.assert_array_equal(chosen["observations"][0], start)
            for t, (obs, _rewards, _dones, infos, _reset) in enumerate(replay):
                assert not any(info.get("idle") for info in infos)
                if t + 1 < 64:  # the next step starts where this one left the slot
                    np.testing.assert_array_equal(chosen["observations"][t + 1], obs)
            model._last_obs = replay[-1][0]
        assert venv.sim.running or venv._open  # episodes went on across rollouts
    finally:
        venv.close()


def test_each_slot_drives_behind_its_own_safety_layer_and_the_replaced_action_is_what_reaches_sumo():
    venv = SlotVecEnv(2, "tiny", safety_layer=True)
    try:
        venv.seed(1)
        venv.reset()
        replaced = 0
        full = np.tile(np.array([1.0, 0.0], dtype=np.float32), (2, 1))
        for _ in range(150):
            expected = {i: sent_action(venv.envs[i], full[i]) for i in venv.sim.running}
            _obs, _rewards, _dones, infos = venv.step(full)
            for i, action in expected.items():
                np.testing.assert_allclose(infos[i]["action"], action)  # what the slot's task scored
                replaced += bool(infos[i]["safety_replaced"])
        assert replaced > 0
        assert venv.get_attr("interventions") == [env.get_wrapper_attr("interventions") for env in venv.envs]
    finally:
        venv.close()


def test_two_shards_of_slots_collect_in_parallel_with_the_contract_of_one():
    from stable_baselines3 import PPO

    from agents.slots import SlotShards

    venv = SlotShards(2, 2, "tiny")
    try:
        venv.seed(3)
        obs = venv.reset()
        assert obs.shape == (4, *venv.observation_space.shape) and len(venv.reset_infos) == 4
        single = SlotVecEnv(2, "tiny", {"sumo_interface": "traci"})  # this process's libsumo is shard 0's
        try:
            single._seeds = [5] * 2  # shard 1's seed: the run's + the index of its first env, as SubprocVecEnv counts
            np.testing.assert_array_equal(single.reset(), obs[2:])
        finally:
            single.close()
        stepped, rewards, dones, infos = venv.step(np.tile(THROTTLE, (4, 1)))
        assert stepped.shape == obs.shape and len(infos) == 4
        model = with_parallel_rollouts(PPO)("MlpPolicy", venv, n_steps=32, batch_size=64, seed=0, device="cpu")
        model.learn(256)
        assert model.num_timesteps >= 256
        assert venv.get_attr("render_mode") == [None] * 4
    finally:
        venv.close()


def test_train_with_four_slots_on_tiny(tmp_path):
    out = train_run(tmp_path, "ppo", "--egos", "4", "--config", str(small_ppo(tmp_path)), steps=1024)
    summary = json.loads((out / "training.json").read_text())
    assert summary["timesteps"] >= 1024
    assert (out / "model.zip").is_file() and "egos: 4" in (out / "config.yaml").read_text()
    lines = (out / "monitor.csv").read_text().splitlines()
    assert len(lines) > 3  # episodes were recorded


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--egos", "0"], "egos must be >= 1"),
        (["--egos", "2", "--algo", "ddpg"], "off-policy"),
        (["--egos", "2", "--backend", "highway"], "backend 'highway'"),
        (["--egos", "3"], "must divide the rollout's n_steps"),
    ],
)
def test_train_refuses_egos_it_cannot_serve_in_one_line(tmp_path, capsys, extra, message):
    args = ["--scenario", "tiny", "--out", str(tmp_path / "run"), "--no-progress", "--total-timesteps", "64", *extra]
    if "--algo" not in extra:
        args += ["--algo", "ppo"]
    assert train.main(args) != 0
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and "Traceback" not in err
    assert not (tmp_path / "run").exists()


def test_the_parallel_env_passes_pettingzoos_api_test_and_agents_leave_and_join():
    pytest.importorskip("pettingzoo")
    from pettingzoo.test import parallel_api_test

    import sumo_env

    env = sumo_env.parallel_env(egos=3, max_cycles=120, scenario="tiny")
    try:
        parallel_api_test(env, num_cycles=120)
        obs, _infos = env.reset(seed=5)
        first = set(env.agents)
        assert len(first) == 3 and set(obs) == first
        joined = left = 0
        while env.agents:
            before = set(env.agents)
            _obs, rewards, terminated, truncated, _info = env.step({a: THROTTLE for a in env.agents})
            left += sum(terminated[a] or truncated[a] for a in before)
            joined += len(set(env.agents) - before)
            assert set(rewards) >= before
        assert left >= 3 and joined >= 1 and set(env.possible_agents) >= first
    finally:
        env.close()


def test_parallel_env_refuses_a_bad_max_cycles_in_one_line():
    pytest.importorskip("pettingzoo")
    import sumo_env

    with pytest.raises(ConfigError, match="max_cycles"):
        sumo_env.parallel_env(egos=2, max_cycles=0, scenario="tiny")


def test_tiled_slots_each_drive_their_own_copy_of_the_network_seen_from_its_centre():
    with MultiEgoSim(3, layout="tiled", scenario="tiny") as sim:
        starts = sim.reset(seed=2)
        for i, start in starts.items():
            assert start.info["entry"].startswith(f"c{i}_") and start.info["exit"].startswith(f"c{i}_")
            assert np.all(np.abs(start.obs) <= 1.0)
        centres = {round(x) for x, _y in sim._references}
        assert len(centres) == 3  # three copies, three centres
        first = _run(sim, 60, seed=4)
        again = _run(sim, 60, seed=4)
        assert all(a[:2] == b[:2] and np.array_equal(a[2], b[2]) for a, b in zip(first, again, strict=True))
        single_copy_x = abs(starts[0].obs[0, 1])
        assert all(abs(s.obs[0, 1]) < 0.9 for s in starts.values()) and single_copy_x < 0.9
    with pytest.raises(ConfigError, match="layout"):
        MultiEgoSim(2, layout="grid", scenario="tiny")


def test_train_tiled_on_tiny(tmp_path):
    out = train_run(tmp_path, "ppo", "--egos", "2", "--layout", "tiled", "--config", str(small_ppo(tmp_path)), steps=512)
    assert (out / "model.zip").is_file() and "layout: tiled" in (out / "config.yaml").read_text()


def _humans_per_copy(sim: MultiEgoSim) -> dict[int, int]:
    from sumo_env.backends.sumo.network import copy_index

    vehicle = sim.backend._sim.vehicle
    counts: dict[int, int] = {}
    for vid in vehicle.getIDList():
        if not vid.startswith("av"):
            k = copy_index(vehicle.getRoadID(vid).lstrip(":"))
            counts[k] = counts.get(k, 0) + 1
    return counts


def test_tile_demand_gives_each_tiled_copy_its_own_density():
    seen: dict[int, int] = {}
    with MultiEgoSim(3, layout="tiled", scenario="tiny", tile_demand=[0.0, 4.0]) as sim:
        assert sim.tile_demand == (0.0, 4.0)
        sim.reset(seed=3)
        for _ in range(40):
            sim.step(dict.fromkeys(sim.running, np.array([0.3, 0.0], dtype=np.float32)))
            for k, n in _humans_per_copy(sim).items():
                seen[k] = seen.get(k, 0) + n
    assert seen.get(1, 0) > 0  # copy 1 at 4x the demand
    assert seen.get(0, 0) == 0 and seen.get(2, 0) == 0  # copies 0 and 2 (0 mod 2) without human drivers


@pytest.mark.parametrize(
    "bad, match",
    [("1.5", "list"), ([1.0, "x"], "numbers"), ([1.0, -0.5], r"in \[0"), ([float("nan")], r"in \[0"), ([True], "numbers")],
)
def test_tile_demand_is_checked_where_it_enters(bad, match):
    with pytest.raises(ConfigError, match=match) as err:
        MultiEgoSim(2, layout="tiled", scenario="tiny", tile_demand=bad)
    assert "\n" not in str(err.value)
    with pytest.raises(ConfigError, match="needs layout 'tiled'"):
        MultiEgoSim(2, scenario="tiny", tile_demand=[1.0, 2.0])


def test_a_run_with_tile_demand_trains_and_resumes_with_it_and_refuses_it_untiled(tmp_path, capsys):
    config = tmp_path / "spread.yml"
    config.write_text("hyperparams: {n_steps: 128}\ntile_demand: [0.5, 2.0]\n")
    out = train_run(tmp_path, "ppo", "--egos", "2", "--layout", "tiled", "--config", str(config), steps=256)
    assert "tile_demand:\n- 0.5\n- 2.0\n" in (out / "config.yaml").read_text()
    assert train.main(["--resume", str(out), "--total-timesteps", "384", "--no-progress"]) == 0
    assert "tile_demand:\n- 0.5\n- 2.0\n" in (out / "config.yaml").read_text()
    code = train.main(["--scenario", "tiny", "--config", str(config), "--out", str(tmp_path / "untiled"), "--no-progress"])
    assert code != 0 and "tile_demand sets each tiled copy's demand" in capsys.readouterr().err
    assert not (tmp_path / "untiled" / "model.zip").exists()


def test_a_slots_vehicle_starts_its_episode_at_the_depart_speed_as_the_single_ego_does():
    import gymnasium as gym

    import sumo_env

    env = gym.make(sumo_env.ENV_ID, scenario="tiny")
    try:
        _obs, info = env.reset(seed=1)
        single = info["speed"]
    finally:
        env.close()
    with MultiEgoSim(3, scenario="tiny") as sim:
        speeds = [s.info["speed"] for s in sim.reset(seed=1).values()]
        for _ in range(60):
            _done, started = sim.step(dict.fromkeys(sim.running, np.array([-0.3, 0.0], dtype=np.float32)))
            speeds += [s.info["speed"] for s in started.values()]
    assert speeds and all(s == pytest.approx(single) for s in speeds)


def test_a_many_slot_run_resumes_as_configured_and_refuses_another_k(tmp_path, capsys):
    out = train_run(tmp_path, "ppo", "--egos", "2", "--config", str(small_ppo(tmp_path)), steps=256)
    assert train.main(["--resume", str(out), "--total-timesteps", "512", "--no-progress"]) == 0
    assert json.loads((out / "training.json").read_text())["timesteps"] >= 512
    assert train.main(["--resume", str(out), "--egos", "4", "--total-timesteps", "768", "--no-progress"]) != 0
    assert "--egos 4 contradicts the run's 2" in capsys.readouterr().err


def test_a_tiled_network_holds_faithful_copies_of_the_original(tmp_path):
    from sumo_env.backends.sumo.network import RoundaboutNetwork, tile_network
    from sumo_env.scenarios import load_scenario

    original = load_scenario("roundabout").network
    tiled = RoundaboutNetwork(tile_network(original, 3, tmp_path))
    base = RoundaboutNetwork(original)
    assert len(tiled.rings) == 3 and len(tiled.od_pairs) == 3 * len(base.od_pairs)
    for edge in base.net.getEdges():
        for k in range(3):
            copy = tiled.net.getEdge(f"c{k}_{edge.getID()}")
            assert copy.getLength() == pytest.approx(edge.getLength(), abs=0.01)
            assert copy.getLaneNumber() == edge.getLaneNumber() and copy.getSpeed() == edge.getSpeed()
    assert len(tiled.yield_links) == 3 * len(base.yield_links)  # the right of way of every junction, copied
    centres = sorted(r.centre[0] for r in tiled.rings)
    assert min(b - a for a, b in zip(centres, centres[1:], strict=False)) > 2 * 60.0  # beyond sensing of each other
