"""The imitation warm start (BC + DAgger) and validation-based checkpoint selection."""

import json

import gymnasium as gym
import numpy as np
import pytest
import torch
import yaml
from helpers import small_ppo, train_run

from agents import evaluate
from agents.pretrain import PretrainConfig, fit
from agents.runconfig import algorithm_class
from tools import select_checkpoint


def test_pretraining_runs_dagger_rounds_and_resets_exploration(tmp_path):
    config = tmp_path / "bc.yml"
    config.write_text("pretrain: {steps: 200, epochs: 5, dagger_rounds: 1, log_std: -2.0}\nhyperparams: {n_steps: 64}\n")
    run = train_run(tmp_path, "ppo", "--config", str(config), "--n-envs", "2", steps=128)  # demos on the in-process env
    summary = json.loads((run / "training.json").read_text())["pretrain"]
    assert [r["driver"] for r in summary["rounds"]] == ["lane-follower", "clone"]
    assert all(r["steps"] >= 200 for r in summary["rounds"])
    assert yaml.safe_load((run / "config.yaml").read_text())["pretrain"]["dagger_rounds"] == 1
    from stable_baselines3 import PPO

    model = PPO.load(run / "model.zip", device="cpu")
    assert float(model.policy.log_std.detach().max()) < -1.5  # exploration std reset to exp(-2), moved little by one update


def test_the_clone_in_offset_and_capped_modes_gets_a_steering_exploration_of_its_own(tmp_path):
    config = tmp_path / "bc.yml"
    config.write_text(
        "env: {observation: following, steering_mode: offset, throttle_mode: acceleration-capped}\n"
        "pretrain: {controller: map-limit, steps: 100, epochs: 2, dagger_rounds: 0, log_std: -2.0, steering_log_std: -3.0}\n"
        "hyperparams: {n_steps: 64}\n"
    )
    run = train_run(tmp_path, "ppo", "--config", str(config), steps=64)
    from stable_baselines3 import PPO

    clone = PPO.load(run / "checkpoints" / "pretrained.zip", device="cpu")
    assert clone.policy.log_std.detach().tolist() == [-2.0, -3.0]
    assert json.loads((run / "training.json").read_text())["pretrain"]["rounds"][0]["driver_success_rate"] > 0


@pytest.mark.parametrize("algo", ["ppo", "trpo", "ddpg"])
def test_fit_clones_actions_and_returns(algo):
    space = gym.spaces.Box(-1.0, 1.0, (9, 7), np.float32)
    env = gym.make("Pendulum-v1")  # any env: the spaces are overridden below
    env.observation_space, env.action_space = space, gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
    model = algorithm_class(algo)("MlpPolicy", env, device="cpu", seed=0, policy_kwargs={"net_arch": [64, 64]})
    rng = np.random.default_rng(0)
    obs = rng.uniform(-1, 1, (2000, 9, 7)).astype(np.float32)
    actions = np.stack([np.tanh(2 * obs[:, 0, 3]), 0.5 * obs[:, 0, 6]], axis=1).astype(np.float32)  # a smooth "controller"
    returns = (10 * obs[:, 0, 3]).astype(np.float32)
    demos = {"obs": obs, "actions": actions, "returns": returns}

    def actor_error() -> float:
        pred = np.stack([model.predict(o, deterministic=True)[0] for o in obs[:200]])
        return float(np.mean((pred - actions[:200]) ** 2))

    before = actor_error()
    losses = fit(model, demos, PretrainConfig(epochs=30, log_std=-1.0), seed=0)
    assert actor_error() < 0.1 * before and losses["actor"] < 0.01
    assert losses["critic"] < 0.1  # values (scaled by the mean |return|) fitted too
    if algo == "ddpg":  # targets follow the cloned networks
        with torch.no_grad():
            o = torch.as_tensor(obs[:5])
            assert torch.allclose(model.policy.actor(o), model.policy.actor_target(o))


def test_checkpoint_selection_uses_validation_seeds_only(tmp_path):
    run = train_run(tmp_path, "ppo", "--config", str(small_ppo(tmp_path)), steps=256)  # checkpoints every 128 steps
    summary = select_checkpoint.select(run, 1, progress=False)
    assert len(summary["candidates"]) >= 3  # two checkpoints and the final model
    assert summary["selected"]["driving_score"] == max(c["driving_score"] for c in summary["candidates"])
    assert (run / "selected" / "model.zip").is_file() and (run / "selected" / "config.yaml").is_file()
    result = json.loads((run / "selection" / f"step{summary['selected']['steps']}" / "eval.json").read_text())
    assert [r["seed"] for r in result["episode_records"]] == [1_010_000_000]  # validation family 0, no test seed
    assert evaluate.main([str(run / "selected"), "--episodes", "1", "--label", "ppo (selected)", "--no-progress"]) == 0
    later = [steps for steps, _ in select_checkpoint.candidates(run, min_steps=200)]
    assert later and min(later) >= 200 and later[-1] == max(c["steps"] for c in summary["candidates"])  # final kept
    assert json.loads((run / "selected" / "eval" / "tiny-sumo" / "eval.json").read_text())["label"] == "ppo (selected)"


def test_a_warm_start_cut_short_leaves_no_model_and_resume_runs_the_whole_recipe(tmp_path, monkeypatch, capsys):
    """Ctrl-C during the imitation phase: no untrained model.zip for evaluate or --resume to accept; --resume then
    runs the warm start again, and a later resume keeps the cloning anchor (its demonstrations were kept)."""
    import agents.pretrain as pretrain_module
    from agents import callbacks, train

    config = tmp_path / "bc.yml"
    config.write_text("pretrain: {steps: 200, epochs: 5, dagger_rounds: 0, anchor_steps: 2}\nhyperparams: {n_steps: 64}\n")
    real = pretrain_module.pretrain

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(pretrain_module, "pretrain", interrupted)
    out = tmp_path / "run"
    flags = ["--scenario", "tiny", "--out", str(out), "--no-progress", "--checkpoint-freq", "64"]
    assert train.main([*flags, "--config", str(config), "--total-timesteps", "128"]) == 130
    assert (out / "config.yaml").is_file() and not (out / "model.zip").exists()
    assert not (out / "checkpoints" / "pretrained.zip").exists()
    calls, anchors = [], []
    monkeypatch.setattr(pretrain_module, "pretrain", lambda *a, **k: calls.append(1) or real(*a, **k))
    real_anchor = callbacks.Anchor
    monkeypatch.setattr(callbacks, "Anchor", lambda *a: anchors.append(len(a[0]["obs"])) or real_anchor(*a))
    assert train.main(["--resume", str(out), "--no-progress"]) == 0
    assert calls == [1] and len(anchors) == 1  # the warm start ran, and RL had its anchor
    assert "imitation warm start first (1 rounds of 200 demonstration steps" in capsys.readouterr().out
    assert json.loads((out / "training.json").read_text())["sessions"][-1]["pretrain"]["rounds"]
    assert train.main(["--resume", str(out), "--total-timesteps", "192", "--no-progress"]) == 0
    assert calls == [1] and len(anchors) == 2 and anchors[1] == anchors[0]  # no second warm start, the same anchor
    (out / train.DEMOS_FILE).unlink()  # a run that did not keep them cannot resume with its anchor: refused
    assert train.main(["--resume", str(out), "--total-timesteps", "256", "--no-progress"]) == 2


def test_a_warm_start_in_a_child_process_gives_the_clone_of_the_in_process_one(tmp_path):
    """train --egos holds this process's libsumo simulation, so its warm start runs in a child with a single-ego env
    of its own: the same seeds, demonstrations and clone as in-process."""
    from agents import train
    from agents.pretrain import pretrain, pretrain_in_child
    from agents.runconfig import RunConfig
    from sumo_env.errors import ConfigError

    warm = PretrainConfig(steps=150, epochs=3, dagger_rounds=1)
    config = RunConfig(algo="ppo", backend="sumo", scenario="tiny", seed=3, pretrain=warm)
    models = [train._new_model(config, _spaces_only(), tmp_path) for _ in range(2)]
    child = pretrain_in_child(models[0], config, progress=False)
    here = pretrain(models[1], config, progress=False)
    assert [r["steps"] for r in child["rounds"]] == [r["steps"] for r in here["rounds"]]
    np.testing.assert_array_equal(child["_demonstrations"]["actions"], here["_demonstrations"]["actions"])
    for (name, a), b in zip(models[0].policy.state_dict().items(), models[1].policy.state_dict().values(), strict=True):
        assert torch.equal(a, b), name
    map_limit = PretrainConfig(controller="map-limit")
    bad = RunConfig(algo="ppo", backend="sumo", scenario="tiny", env={"observation": "table1"}, pretrain=map_limit)
    with pytest.raises(ConfigError, match="pretrain: .*context row"):  # the child's failure comes back as one line
        pretrain_in_child(models[0], bad, progress=False)


def _spaces_only() -> gym.Env:
    """A stand-in env with the tiny scenario's spaces (SB3 builds the model from them)."""
    import sumo_env

    env = gym.make(sumo_env.ENV_ID, scenario="tiny")
    spaces = env.observation_space, env.action_space
    env.close()
    stub = gym.make("Pendulum-v1")
    stub.observation_space, stub.action_space = spaces
    return stub


def test_train_with_egos_clones_in_a_child_and_freezes_the_actor_then_the_anchor_decays(tmp_path):
    config = tmp_path / "ft.yml"
    config.write_text(
        "pretrain: {steps: 150, epochs: 3, dagger_rounds: 0, anchor_steps: 2, anchor_decay: 0.5, actor_frozen_rollouts: 2}\n"
        "hyperparams: {n_steps: 128}\n"
    )
    run = train_run(tmp_path, "ppo", "--egos", "2", "--layout", "tiled", "--config", str(config), steps=512)
    summary = json.loads((run / "training.json").read_text())["pretrain"]
    assert [r["driver"] for r in summary["rounds"]] == ["lane-follower"]
    from stable_baselines3 import PPO

    from agents.callbacks import actor_parameters

    clone = PPO.load(run / "checkpoints" / "pretrained.zip", device="cpu").policy
    frozen = PPO.load(run / "checkpoints" / "model_256_steps.zip", device="cpu").policy  # after 2 rollouts
    final = PPO.load(run / "model.zip", device="cpu").policy
    critic = [k for k in clone.state_dict() if k not in actor_parameters(clone)]
    assert critic and all(k.startswith(("mlp_extractor.value_net.", "value_net.")) for k in critic)
    for name in actor_parameters(clone):
        assert torch.equal(clone.state_dict()[name], frozen.state_dict()[name]), name  # only the critic learned
    assert any(not torch.equal(clone.state_dict()[k], frozen.state_dict()[k]) for k in critic)
    assert any(not torch.equal(frozen.state_dict()[k], final.state_dict()[k]) for k in actor_parameters(clone))


def test_the_anchor_decays_by_rollout_from_the_runs_start():
    from agents.callbacks import Anchor

    recorded = []

    class Model:  # what the callback reads of an SB3 model
        n_steps, n_envs, num_timesteps = 64, 2, 0

        def lr_schedule(self, _):
            return 1e-3

    model = Model()
    model.logger = type("Logger", (), {"record": lambda _self, key, value: recorded.append(value)})()
    model.policy = small = torch.nn.Linear(1, 1)
    small.set_training_mode = lambda _mode: None
    small.actor = small
    demos = {"obs": np.zeros((8, 1), np.float32), "actions": np.zeros((8, 1), np.float32)}
    for start in (0, 3 * 128):  # a fresh run, and one resumed after 3 rollouts
        model.num_timesteps = start
        callback = Anchor(demos, PretrainConfig(anchor_steps=1, anchor_weight=2.0, anchor_decay=0.5), seed=0)
        callback.init_callback(model)
        callback.on_rollout_end()
        callback.on_rollout_end()
    assert recorded == pytest.approx([2e-3, 1e-3, 2.5e-4, 1.25e-4])


def test_the_steering_keeps_its_own_anchor_while_the_throttles_fades():
    """steering_anchor_decay 1 beside anchor_decay 0.5: the throttle's rate halves per rollout, the steering's stays;
    once the throttle's has decayed to nothing, only the steering is cloned (its output row moves, the throttle's
    does not)."""
    from agents.callbacks import Anchor

    recorded: dict[str, list[float]] = {}

    class Model:
        n_steps, n_envs, num_timesteps = 64, 2, 0

        def lr_schedule(self, _):
            return 1e-3

    model = Model()
    model.logger = type("Logger", (), {"record": lambda _self, key, value: recorded.setdefault(key, []).append(value)})()
    model.policy = small = torch.nn.Linear(1, 2)
    small.set_training_mode = lambda _mode: None
    small.actor = small
    demos = {"obs": np.ones((8, 1), np.float32), "actions": np.ones((8, 2), np.float32)}
    cfg = PretrainConfig(anchor_steps=3, anchor_decay=0.5, steering_anchor_decay=1.0)
    model.num_timesteps = 20 * 128  # resumed after 20 rollouts: the throttle's anchor is below 1e-3 of its start
    callback = Anchor(demos, cfg, seed=0)
    callback.init_callback(model)
    before = small.weight.detach().clone()
    callback.on_rollout_end()
    assert recorded["pretrain/anchor_lr"] == pytest.approx([1e-3 * 0.5**20])
    assert recorded["pretrain/steering_anchor_lr"] == pytest.approx([1e-3])
    assert torch.equal(small.weight[0], before[0]) and not torch.equal(small.weight[1], before[1])
    assert len(callback.optimizers) == 2
    # the same decay for both is the one-optimizer anchor of before
    assert len(Anchor(demos, PretrainConfig(anchor_steps=1, anchor_decay=0.5, steering_anchor_decay=0.5), 0).groups) == 1


@pytest.mark.parametrize(
    "section, message",
    [
        ("{anchor_decay: 0}", "anchor_decay must be in"),
        ("{anchor_decay: 1.5}", "anchor_decay must be in"),
        ("{steering_anchor_decay: 0}", "steering_anchor_decay must be in (0, 1]"),
        ("{steering_anchor_decay: slow}", "steering_anchor_decay"),
        ("{steering_anchor_decay: 1.0}", "steering_anchor_decay needs the anchor"),
        ("{actor_frozen_rollouts: -1}", "actor_frozen_rollouts must be >= 0"),
        ("{steering_log_std: 5}", "steering_log_std must be in [-20, 2]"),
        ("{steering_log_std: wide}", "steering_log_std"),
    ],
)
def test_bad_fine_tuning_options_are_refused_in_one_line(tmp_path, capsys, section, message):
    from agents import train

    config = tmp_path / "bad.yml"
    config.write_text(f"pretrain: {section}\n")
    assert train.main(["--scenario", "tiny", "--config", str(config), "--out", str(tmp_path / "run"), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and not (tmp_path / "run").exists()


def test_a_frozen_actor_needs_an_actor_critic_policy(tmp_path, capsys):
    from agents import train

    config = tmp_path / "bad.yml"
    config.write_text("pretrain: {actor_frozen_rollouts: 3}\n")
    args = ["--algo", "ddpg", "--scenario", "tiny", "--config", str(config), "--out", str(tmp_path / "run"), "--no-progress"]
    assert train.main(args) == 2
    assert "actor_frozen_rollouts is for PPO/TRPO" in capsys.readouterr().err
