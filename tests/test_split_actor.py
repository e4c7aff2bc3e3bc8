"""policy_kwargs.split_actions: one actor network per action dimension (agents.split_actor)."""

import json

import numpy as np
import pytest
import torch
from helpers import train_run
from stable_baselines3 import PPO
from test_pretrain import _spaces_only

from agents.fast_policy import FastPolicy
from agents.split_actor import BlockLinear, SplitActorPolicy


def _policy(seed: int = 0) -> SplitActorPolicy:
    torch.manual_seed(seed)
    return PPO(SplitActorPolicy, _spaces_only(), n_steps=64, policy_kwargs={"net_arch": [8, 6]}, device="cpu").policy


def _off_block(policy: SplitActorPolicy) -> list[torch.Tensor]:
    return [m.weight[m.mask == 0] for m in [*policy.mlp_extractor.policy_net, policy.action_net] if isinstance(m, BlockLinear)]


def _throttle_and_steering(policy: SplitActorPolicy, obs: torch.Tensor) -> torch.Tensor:
    with torch.no_grad():
        return policy.get_distribution(obs).distribution.mean


def test_each_action_has_a_network_of_its_own_and_a_step_on_one_leaves_the_other():
    policy = _policy()
    pi = [m for m in policy.mlp_extractor.policy_net if isinstance(m, torch.nn.Linear)]
    assert [tuple(m.weight.shape)[0] for m in pi] == [16, 12]  # [8, 6] per dimension, two dimensions
    assert isinstance(pi[1], BlockLinear) and not isinstance(pi[0], BlockLinear)
    assert all(torch.count_nonzero(w) == 0 for w in _off_block(policy))
    obs = torch.as_tensor(np.random.default_rng(0).normal(size=(32, *policy.observation_space.shape)), dtype=torch.float32)
    before = _throttle_and_steering(policy, obs)
    # a few Adam steps on the steering's cloning loss alone (the anchor's steering optimizer)
    opt = torch.optim.Adam(policy.parameters(), lr=1e-2)
    for _ in range(5):
        loss = (policy.get_distribution(obs).distribution.mean[:, 1] - 1.0).pow(2).mean()
        opt.zero_grad()
        loss.backward()
        opt.step()
    after = _throttle_and_steering(policy, obs)
    assert torch.equal(after[:, 0], before[:, 0])  # the throttle did not move
    assert not torch.allclose(after[:, 1], before[:, 1])
    assert all(torch.count_nonzero(w) == 0 for w in _off_block(policy))


def test_the_rollout_workers_numpy_forward_gives_the_policys_own_figures():
    policy = _policy(1)
    fast = FastPolicy(policy, seed=0)
    assert FastPolicy.supports(policy)
    obs = np.random.default_rng(1).normal(size=(4, *policy.observation_space.shape)).astype(np.float32)
    with torch.no_grad():
        mean = policy.get_distribution(torch.as_tensor(obs)).distribution.mean.numpy()
        values = policy.predict_values(torch.as_tensor(obs)).numpy()[:, 0]
    x = obs.reshape(len(obs), -1)
    np.testing.assert_allclose(fast._forward(fast._forward(x, fast.pi), [fast.action]), mean, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(fast.batch(obs)[1], values, rtol=1e-5, atol=1e-6)


def test_a_run_with_split_actions_clones_trains_saves_and_loads_them_split(tmp_path):
    config = tmp_path / "split.yml"
    config.write_text(
        "hyperparams: {n_steps: 128, policy_kwargs: {net_arch: [16, 16], split_actions: true}}\n"
        "pretrain: {steps: 150, epochs: 2, dagger_rounds: 0, anchor_steps: 2, anchor_decay: 0.5, steering_anchor_decay: 1.0}\n"
    )
    run = train_run(tmp_path, "ppo", "--egos", "2", "--layout", "tiled", "--config", str(config), steps=384)
    assert json.loads((run / "training.json").read_text())["pretrain"]["rounds"]
    for path in (run / "checkpoints" / "pretrained.zip", run / "model.zip"):
        policy = PPO.load(path, device="cpu").policy
        assert isinstance(policy, SplitActorPolicy)
        widths = [m.weight.shape[0] for m in policy.mlp_extractor.policy_net if isinstance(m, torch.nn.Linear)]
        assert widths == [32, 32]
        assert all(torch.count_nonzero(w) == 0 for w in _off_block(policy)), path
    from agents import evaluate

    assert (
        evaluate.main(
            [str(run), "--episodes", "1", "--seed", "0", "--plots", "0", "--out", str(tmp_path / "ev"), "--no-progress"]
        )
        == 0
    )


@pytest.mark.parametrize(
    "line, algo, message",
    [
        ("{split_actions: yes please}", "ppo", "split_actions must be true or false"),
        ("{split_actions: true}", "ddpg", "split_actions needs a Gaussian actor-critic (PPO, TRPO), not DDPG"),
    ],
)
def test_bad_split_actions_are_refused_in_one_line(tmp_path, capsys, line, algo, message):
    from agents import train

    config = tmp_path / "bad.yml"
    config.write_text(f"hyperparams: {{policy_kwargs: {line}}}\n")
    args = ["--algo", algo, "--scenario", "tiny", "--config", str(config), "--out", str(tmp_path / "run"), "--no-progress"]
    assert train.main(args) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and not (tmp_path / "run").exists()
