"""A vector env that steps one env in the training process and the others in subprocess workers.

With SB3's SubprocVecEnv, the training process sleeps while its workers step, and on a
machine with as many cores as workers it still needs a core to send actions, wake up and
unpickle results: measured on 2 cores, 2 workers gave 1.51-1.74x one worker. Here env 0
lives in the training process (pinned to the first CPU) and steps while workers 1..n-1
(pinned to the next CPUs) step theirs, so the process that would have waited does a
worker's share, and a worker's reply is usually ready when it is collected.

libsumo allows one simulation per process, so the training process must not run another
SUMO env beside env 0 (evaluation runs in its own process; the backend's one-per-process
guard says so in one line otherwise).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv


class HybridVecEnv(VecEnv):
    """``n`` envs: ``env_fns[0]`` in this process, the rest in :class:`SubprocVecEnv` workers."""

    def __init__(self, env_fns: Sequence[Callable[[], gym.Env]], pin: bool = True, start_method: str | None = None):
        if not env_fns:
            raise ValueError("HybridVecEnv needs at least one env factory")
        self._affinity = os.sched_getaffinity(0) if pin and hasattr(os, "sched_setaffinity") else None
        if self._affinity is not None:
            os.sched_setaffinity(0, {min(self._affinity)})  # workers pin themselves to the next CPUs (agents.envs)
        self.local = DummyVecEnv([env_fns[0]])
        self.remote = SubprocVecEnv(list(env_fns[1:]), start_method=start_method) if len(env_fns) > 1 else None
        super().__init__(len(env_fns), self.local.observation_space, self.local.action_space)
        self._local_action: np.ndarray | None = None

    # -- stepping -------------------------------------------------------------------------------
    def step_async(self, actions: np.ndarray) -> None:
        if self.remote is not None:
            self.remote.step_async(actions[1:])
        self._local_action = actions[:1]

    def step_wait(self) -> Any:
        self.local.step_async(self._local_action)
        obs, rewards, dones, infos = self.local.step_wait()  # while the workers step theirs
        if self.remote is None:
            return obs, rewards, dones, infos
        r_obs, r_rewards, r_dones, r_infos = self.remote.step_wait()
        return (np.concatenate([obs, r_obs]), np.concatenate([rewards, r_rewards]), np.concatenate([dones, r_dones]),
                [*infos, *r_infos])  # fmt: skip

    def reset(self) -> np.ndarray:
        self._pass_options()
        if self.remote is None:
            obs = self.local.reset()
            self.reset_infos = self.local.reset_infos
            return obs
        remote_obs = self.remote.reset()
        obs = self.local.reset()
        self.reset_infos = [*self.local.reset_infos, *self.remote.reset_infos]
        return np.concatenate([obs, remote_obs])

    def _pass_options(self) -> None:
        """Hand the seeds and options set on us (VecEnv.seed / set_options) to the two halves."""
        self.local._seeds, self.local._options = self._seeds[:1], self._options[:1]
        if self.remote is not None:
            self.remote._seeds, self.remote._options = self._seeds[1:], self._options[1:]
        self._reset_seeds()
        self._reset_options()

    def close(self) -> None:
        if self.remote is not None:
            self.remote.close()
        self.local.close()
        if self._affinity is not None:
            os.sched_setaffinity(0, self._affinity)  # this process may use its CPUs again
            self._affinity = None

    # -- attribute access, split by index -------------------------------------------------------
    def _split(self, indices: Any) -> tuple[list[int], list[int]]:
        idx = list(self._get_indices(indices))
        return [i for i in idx if i == 0], [i - 1 for i in idx if i > 0]

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        local, remote = self._split(indices)
        out = self.local.get_attr(attr_name, local) if local else []
        return out + (self.remote.get_attr(attr_name, remote) if remote and self.remote is not None else [])

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        local, remote = self._split(indices)
        if local:
            self.local.set_attr(attr_name, value, local)
        if remote and self.remote is not None:
            self.remote.set_attr(attr_name, value, remote)

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any) -> list[Any]:
        local, remote = self._split(indices)
        out = self.local.env_method(method_name, *method_args, indices=local, **method_kwargs) if local else []
        if remote and self.remote is not None:
            out += self.remote.env_method(method_name, *method_args, indices=remote, **method_kwargs)
        return out

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        local, remote = self._split(indices)
        out = self.local.env_is_wrapped(wrapper_class, local) if local else []
        return out + (self.remote.env_is_wrapped(wrapper_class, remote) if remote and self.remote is not None else [])

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [*self.local.get_images(), *(self.remote.get_images() if self.remote is not None else [])]
