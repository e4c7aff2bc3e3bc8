"""tools.replay_episodes: a model's test episodes replayed with their seeds, the last steps of each as a table."""

from helpers import train_run

from agents import evaluate
from tools import replay_episodes


def test_replayed_episodes_are_the_recorded_ones_and_bad_input_is_one_line(tmp_path, capsys):
    run = train_run(tmp_path, "ppo", "--config", str(_extended(tmp_path)), steps=128)
    out = tmp_path / "e"
    assert evaluate.main([str(run), "--episodes", "2", "--no-progress", "--plots", "0", "--out", str(out)]) == 0
    text = replay_episodes.replay(run, out, which="all", last=3)
    assert text.startswith(f"# all of {run} on {out} (2 of 2 episodes)")
    assert text.count("## seed ") == 2 and "differs" not in text  # the same episodes as the evaluation's
    assert text.count("| t (s) |") == 2 and all(len(block.split("\n| ")) >= 3 for block in text.split("## seed ")[1:])
    assert replay_episodes.main([str(run), "--eval", str(tmp_path / "nothing")]) == 2
    assert "not an evaluate result" in capsys.readouterr().err
    assert replay_episodes.main([str(run), "--eval", str(out), "--last", "0"]) == 2


def _extended(tmp_path):
    path = tmp_path / "ext.yml"
    path.write_text("hyperparams: {n_steps: 128}\nenv: {observation: following}\n")
    return path


def test_an_evaluation_at_the_scenarios_own_demand_replays_at_it_for_a_run_trained_denser(tmp_path):
    config = tmp_path / "dense.yml"
    config.write_text("hyperparams: {n_steps: 128}\nenv: {observation: following, demand_scale: 2.0}\n")
    run = train_run(tmp_path, "ppo", "--config", str(config), steps=128)
    out = tmp_path / "e1"
    assert evaluate.main([str(run), "--episodes", "3", "--demand", "1", "--no-progress", "--plots", "0", "--out", str(out)]) == 0
    text = replay_episodes.replay(run, out / "demand-1", which="all", last=2)
    assert text.count("## seed ") == 3 and "differs" not in text  # demand x1, not the run's x2
