"""The algorithm table (agents.algorithms): each entry's class and signature, and a new algorithm as one entry."""

import json

import pytest
from helpers import train_run

from agents import algorithms, evaluate, runconfig
from sumo_env.errors import ConfigError
from sumo_env.scenarios import load_scenario


def test_the_table_names_the_papers_three_algorithms_and_sac_with_their_classes():
    assert algorithms.names() == ("ddpg", "ppo", "sac", "trpo")
    table = (("ddpg", "DDPG", False), ("ppo", "PPO", True), ("sac", "SAC", False), ("trpo", "TRPO", True))
    for name, cls_name, on_policy in table:
        algorithm = algorithms.get(name)
        assert algorithm.sb3_class().__name__ == cls_name and algorithm.on_policy is on_policy
    with pytest.raises(ConfigError, match="unknown algorithm 'td3'; known: ddpg, ppo, sac, trpo"):
        algorithms.get("td3")


def test_sac_trains_and_its_model_is_told_from_ddpgs(tmp_path, capsys):
    """SAC's zip holds every key DDPG's signature names: the table tells them apart, so evaluate loads each with its
    own class; SAC's learned entropy coefficient ("auto") is accepted, a warm start refused in one line."""
    sac = train_run(tmp_path, "sac", steps=300)
    ddpg = train_run(tmp_path, "ddpg", steps=300)
    assert evaluate.main([str(sac), "--episodes", "1", "--no-progress"]) == 0
    assert json.loads((sac / "eval" / "tiny-sumo" / "eval.json").read_text())["label"] == "sac"
    assert evaluate.main([str(ddpg), "--episodes", "1", "--no-progress"]) == 0
    assert json.loads((ddpg / "eval" / "tiny-sumo" / "eval.json").read_text())["label"] == "ddpg"
    config = tmp_path / "warm.yml"
    config.write_text("pretrain: {steps: 100}\nhyperparams: {ent_coef: auto_0.5}\n")
    with pytest.raises(ConfigError, match="--algo sac takes no imitation warm start"):
        runconfig.build("sac", "sumo", load_scenario("tiny"), config)
    config.write_text("hyperparams: {ent_coef: automatic}\n")
    with pytest.raises(ConfigError, match="'auto' or 'auto_<initial value>'"):
        runconfig.build("sac", "sumo", load_scenario("tiny"), config)


def test_our_hyperparameter_keys_belong_to_the_algorithm_that_knows_them(tmp_path):
    config = tmp_path / "c.yml"
    config.write_text("hyperparams: {action_noise_sigma: 0.1}\n")
    assert runconfig.build("ddpg", "sumo", load_scenario("tiny"), config).hyperparams["action_noise_sigma"] == 0.1
    with pytest.raises(ConfigError, match="unknown hyperparameter.*action_noise_sigma.*PPO"):
        runconfig.build("ppo", "sumo", load_scenario("tiny"), config)
    kwargs = algorithms.get("ddpg").sb3_kwargs({"action_noise_sigma": 0.3, "tau": 0.01}, 2)
    assert "action_noise_sigma" not in kwargs and kwargs["tau"] == 0.01
    assert kwargs["action_noise"]._sigma.tolist() == [0.3, 0.3]


def test_ddpg_noise_is_one_std_or_one_per_action_dimension(tmp_path):
    """As PPO/TRPO's per-action log_std_init: a narrow steering noise beside the throttle's (lab notes 21)."""
    kwargs = algorithms.get("ddpg").sb3_kwargs({"action_noise_sigma": [0.2, 0.05]}, 2)
    assert kwargs["action_noise"]._sigma.tolist() == [0.2, 0.05]
    with pytest.raises(ConfigError, match="3 values for an action of 2"):
        algorithms.get("ddpg").sb3_kwargs({"action_noise_sigma": [0.2, 0.05, 0.1]}, 2)
    config = tmp_path / "c.yml"
    refused = (("[0.2]", "list of 2"), ("[0.2, -0.1]", r"in \[0, 2\]"), ("[0.2, .nan]", r"in \[0, 2\]"), ("[true, 0.1]", "a std"))
    for bad, match in refused:
        config.write_text(f"hyperparams: {{action_noise_sigma: {bad}}}\n")
        with pytest.raises(ConfigError, match=match):
            runconfig.build("ddpg", "sumo", load_scenario("tiny"), config)
    config.write_text("hyperparams: {action_noise_sigma: [0.2, 0.05]}\n")
    assert runconfig.build("ddpg", "sumo", load_scenario("tiny"), config).hyperparams["action_noise_sigma"] == [0.2, 0.05]


@pytest.mark.slow
def test_a_new_algorithm_is_one_entry_and_trains_evaluates_and_is_told_apart(tmp_path, monkeypatch):
    """A2C, registered in one line (no hyperparameter file: SB3's defaults), trains with the fast rollouts, saves,
    and evaluate reads it back; its zip is not mistaken for PPO's or TRPO's."""
    a2c = algorithms.Algorithm(
        "a2c", "stable_baselines3", "A2C", on_policy=True, signature=("gae_lambda",), absent=("clip_range", "cg_max_steps")
    )  # A2C writes no key of its own
    monkeypatch.setitem(algorithms.ALGORITHMS, "a2c", a2c)
    run = train_run(tmp_path, "a2c", steps=128)
    assert evaluate.saved_algo(run / "model.zip") == "a2c"
    ppo = train_run(tmp_path, "ppo", steps=128)
    assert evaluate.saved_algo(ppo / "model.zip") == "ppo"  # the new entry does not claim PPO's zips
    assert evaluate.main([str(run), "--episodes", "1", "--no-progress", "--plots", "0", "--out", str(tmp_path / "e")]) == 0
    assert json.loads((tmp_path / "e" / "eval.json").read_text())["algo"] == "a2c"


def test_an_annealed_learning_rate_falls_to_its_final_value_and_resume_goes_on_down_the_line(tmp_path):
    """``learning_rate_final``: every algorithm's learning rate annealed linearly from ``learning_rate`` (or the
    class's default) to it over the run's total; a run resumed to its own target carries on where the line stood."""
    kwargs = algorithms.get("ppo").sb3_kwargs({"learning_rate": 3.0e-4, "learning_rate_final": 3.0e-5}, 2)
    schedule = kwargs["learning_rate"]
    assert "learning_rate_final" not in kwargs
    assert schedule(1.0) == pytest.approx(3.0e-4) and schedule(0.5) == pytest.approx(1.65e-4)
    assert schedule(0.0) == pytest.approx(3.0e-5)
    assert algorithms.get("ddpg").sb3_kwargs({"learning_rate_final": 1.0e-4}, 2)["learning_rate"](1.0) == pytest.approx(1.0e-3)
    config = tmp_path / "c.yml"
    for bad in ("0", "-1.0e-4", ".nan", "fast"):
        config.write_text(f"hyperparams: {{learning_rate_final: {bad}}}\n")
        with pytest.raises(ConfigError, match="hyperparams.learning_rate_final must be"):
            runconfig.build("trpo", "sumo", load_scenario("tiny"), config)
    config.write_text("hyperparams: {learning_rate: 1.0e-3, learning_rate_final: 1.0e-4, n_steps: 128, batch_size: 64}\n")
    run = train_run(tmp_path, "ppo", "--config", str(config), steps=256)
    from stable_baselines3 import PPO

    def rate(model):
        return model.policy.optimizer.param_groups[0]["lr"]

    first = PPO.load(run / "model.zip")
    assert rate(first) == pytest.approx(1.0e-4)  # the last update of the run ran at the line's end
    assert first.lr_schedule(1.0) == pytest.approx(1.0e-3)  # the zip keeps the line, not a number
    from agents import train

    assert train.main(["--resume", str(run), "--total-timesteps", "512", "--no-progress"]) == 0
    done = PPO.load(run / "model.zip")
    assert done.lr_schedule(0.5) == pytest.approx(5.5e-4) and rate(done) == pytest.approx(1.0e-4)
