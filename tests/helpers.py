"""Helpers shared by the agents' tests: short training runs and small envs."""

from __future__ import annotations

import os
from pathlib import Path

import gymnasium as gym

from agents import train

ROOT = Path(__file__).resolve().parents[1]


def train_run(tmp_path: Path, algo: str, *extra: str, steps: int = 256, backend: str = "sumo", scenario: str = "tiny") -> Path:
    """A short training run in ``tmp_path`` (checkpoints every 128 steps); returns its folder."""
    out = tmp_path / f"{algo}-{backend}"
    code = train.main(
        [
            "--backend",
            backend,
            "--algo",
            algo,
            "--scenario",
            scenario,
            "--total-timesteps",
            str(steps),
            "--out",
            str(out),
            "--no-progress",
            "--checkpoint-freq",
            "128",
            *extra,
        ]
    )
    assert code == 0
    return out


def small_ppo(tmp_path: Path) -> Path:
    """A --config file with 128-step PPO rollouts."""
    path = tmp_path / "small.yml"
    path.write_text("hyperparams: {n_steps: 128}\n")
    return path


def pendulum() -> gym.Env:
    return gym.make("Pendulum-v1")


def failing_pendulum() -> gym.Env:
    def boom(action):
        raise ValueError("boom in step")

    return gym.wrappers.TransformAction(gym.make("Pendulum-v1"), boom, gym.make("Pendulum-v1").action_space)


def dying_pendulum() -> gym.Env:
    def die(action):
        os._exit(3)

    return gym.wrappers.TransformAction(gym.make("Pendulum-v1"), die, gym.make("Pendulum-v1").action_space)
