"""HybridVecEnv: env 0 steps in the training process, the others in workers reached through shared memory.

What kept two SubprocVecEnv workers on two cores from doubling one (measured here, SUMO
roundabout, random actions): each step is a pipe round trip, and waking a process blocked
on a pipe costs this machine about 0.13 ms each way; the sleeping core also steps the env
itself slower when it wakes (0.69-0.75 ms against 0.57 ms in a busy process), so one
worker ran at 964 steps/s against 1766 for the same env in-process, and the training
process, idle while it waits, still needs a core for the wake-ups. Here:

* env 0 lives in the training process, which steps it while the workers step theirs, so
  the process that used to wait does a worker's share;
* actions and results travel through shared memory: the worker spins (yielding the CPU to
  anything else runnable) on a step counter instead of sleeping on a pipe, measured 0.06 ms
  per round trip against 0.26-0.34 ms; after :data:`SPIN_SECONDS` without work (PPO's
  update phase) it goes to sleep on its pipe, and is woken through it;
* the training process pins itself to the first CPU and worker k to CPU k (mod the CPUs),
  as agents.envs does for SubprocVecEnv workers.

Lock-step stepping still waits, at every step, for the slowest env: SUMO's step time varies
from step to step and a reset costs several steps, and the workers idle while the training
process computes the actions. For PPO and TRPO, :class:`ParallelRollouts` removes that wait:
the policy is fixed during a rollout, so every env runs its whole rollout at once, the
workers on a copy of the policy (:meth:`HybridVecEnv.collect`), and SB3's own collection
loop then reads the recorded steps. DDPG (one gradient step per env step) stays in lock-step.

Results keep SubprocVecEnv's contract: auto-reset on done with ``terminal_observation`` and
``TimeLimit.truncated`` in the info, ``reset_infos``, seeds and options applied on the next
reset. libsumo allows one simulation per process, so the training process must not run
another SUMO env beside env 0.

The parts live in their own modules: the numpy copy of the policy and the rollout recorder in
:mod:`agents.fast_policy`, the worker processes (the shared-memory protocol, and
:class:`TimedSubprocVecEnv` for ``--vec-env subproc``) in :mod:`agents.workers`; this module holds
the vector env, the replay of recorded rollouts and :class:`ParallelRollouts`, and re-exports the
names it always had.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import pickle
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv

from agents.fast_policy import FastPolicy, rollout
from agents.workers import TimedSubprocVecEnv, WorkerError, _Remote, _unwrap

__all__ = [
    "FastPolicy",
    "HybridVecEnv",
    "ParallelRollouts",
    "RecordedReplay",
    "TimedSubprocVecEnv",
    "WorkerError",
    "replay_records",
    "rollout",
    "with_parallel_rollouts",
]


class RecordedReplay:
    """Mixin for a VecEnv whose ``collect`` runs whole rollouts and leaves them in ``self._replay``
    (:func:`replay_records`): step_wait then hands them out, one recorded step at a time
    (:class:`ParallelRollouts` drives it). HybridVecEnv and the many-slot envs of :mod:`agents.slots`."""

    _replay: list[tuple] | None
    reset_infos: list[dict]

    def _replay_step(self) -> Any:
        obs, rewards, dones, infos, reset_infos = self._replay.pop()
        if not self._replay:
            self._replay = None
        self.reset_infos = [new if done else old for new, old, done in zip(reset_infos, self.reset_infos, dones, strict=True)]
        return obs, rewards, dones, infos

    def end_replay(self) -> None:
        """Drop the recorded steps not handed out (collection stopped early)."""
        self._replay = None


class HybridVecEnv(RecordedReplay, VecEnv):
    """``n`` envs: ``env_fns[0]`` in this process, the rest in shared-memory workers (module docstring)."""

    def __init__(self, env_fns: Sequence[Callable[[], gym.Env]], pin: bool = True, start_method: str = "forkserver"):
        if not env_fns:
            raise ValueError("HybridVecEnv needs at least one env factory")
        # pinning pays with workers; a lone env keeps this process free to run where the scheduler puts it
        pin = pin and len(env_fns) > 1
        self._affinity = os.sched_getaffinity(0) if pin and hasattr(os, "sched_setaffinity") else None
        cpus = sorted(self._affinity) if self._affinity is not None else None
        self.local = DummyVecEnv([env_fns[0]])
        size = int(np.prod(self.local.action_space.shape))
        ctx = mp.get_context(start_method if start_method in mp.get_all_start_methods() else None)
        self.remotes = [_Remote(ctx, fn, size, cpus) for fn in env_fns[1:]]
        if cpus is not None:
            os.sched_setaffinity(0, {cpus[0]})  # worker k pins itself to CPU k (agents.envs)
        super().__init__(len(env_fns), self.local.observation_space, self.local.action_space)
        self._local_action: np.ndarray | None = None
        self._local_obs: np.ndarray | None = None  # env 0's latest observation, where its next rollout starts
        self._replay: list[tuple] | None = None  # recorded steps that step_wait hands out (collect_rollouts)
        self.closed = False

    @property
    def processes(self) -> list[Any]:
        return [r.process for r in self.remotes]

    # -- stepping -------------------------------------------------------------------------------
    def step_async(self, actions: np.ndarray) -> None:
        if self._replay is not None:  # the envs took these steps already (collect)
            return
        for remote, action in zip(self.remotes, actions[1:], strict=True):
            remote.step_async(action)
        self._local_action = actions[:1]

    def step_wait(self) -> Any:
        if self._replay is not None:
            return self._replay_step()
        self.local.step_async(self._local_action)
        obs, rewards, dones, infos = self.local.step_wait()  # while the workers step theirs
        self._local_obs = obs[0]
        if not self.remotes:
            return obs, rewards, dones, infos
        results = [r.step_wait() for r in self.remotes]
        all_obs = np.concatenate([obs, np.stack([res[0] for res in results])])
        all_rewards = np.concatenate([rewards, np.array([res[1] for res in results], dtype=rewards.dtype)])
        all_dones = np.concatenate([dones, np.array([res[2] for res in results], dtype=bool)])
        self.reset_infos = [
            self.local.reset_infos[0] if dones[0] else self.reset_infos[0],
            *(res[4] if res[2] else self.reset_infos[i + 1] for i, res in enumerate(results)),
        ]
        return all_obs, all_rewards, all_dones, [*infos, *(res[3] for res in results)]

    def reset(self) -> np.ndarray:
        for i, remote in enumerate(self.remotes, 1):
            remote.send(("reset", self._seeds[i], self._options[i]))
        if self._seeds[0] is not None:  # the local env's share of seed() and set_options(), through its public API
            self.local.seed(self._seeds[0])
        self.local.set_options(self._options[:1])
        obs = self.local.reset()
        self._local_obs = obs[0]
        replies = [_unwrap(r.receive(), r.process.pid) for r in self.remotes]
        self.reset_infos = [*self.local.reset_infos, *(reply[2] for reply in replies)]
        self._reset_seeds()
        self._reset_options()
        return np.concatenate([obs, *(reply[1][None] for reply in replies)]) if replies else obs

    # -- whole rollouts in parallel (ParallelRollouts) --------------------------------------------
    def collect(self, policy: Any, n_steps: int) -> dict[str, np.ndarray]:
        """Every env runs ``n_steps`` of ``policy`` on its own, at its own pace: env 0 here, the
        others in their workers on a copy of it. Nothing waits on the slowest env at each step,
        as lock-step stepping must (see :class:`ParallelRollouts`).

        The steps are then handed out by step_wait, in order, to the wrappers above and the
        algorithm's own collection loop; returns what the policy saw and chose at each step:
        observations (n_steps, n_envs, ...), actions (n_steps, n_envs, dim), values and
        log_probs (n_steps, n_envs)."""
        import torch as th

        if self._local_obs is None:
            raise RuntimeError("HybridVecEnv.collect before reset")
        seeds = th.randint(0, 2**31 - 1, (len(self.remotes) + 1,)).tolist()  # from the algorithm's seeded torch stream
        if self.remotes:
            blob = pickle.dumps(policy, protocol=pickle.HIGHEST_PROTOCOL)
            for remote, seed in zip(self.remotes, seeds[1:], strict=True):
                remote.start_rollout(n_steps, blob, seed)
        try:
            local, self._local_obs = rollout(self.local.envs[0], policy, self._local_obs, n_steps, seed=seeds[0])
            records = [local, *(remote.finish_rollout() for remote in self.remotes)]
        except BaseException:  # an env failed or Ctrl-C: no worker may be left mid-rollout
            for remote in self.remotes:
                remote.abort_rollout()
            raise
        if any(len(rec["obs"]) != n_steps for rec in records):
            raise RuntimeError("HybridVecEnv.collect: a rollout ended early")
        return replay_records(self, records)

    def close(self) -> None:
        if self.closed:
            return
        for remote in self.remotes:  # a few seconds at most, whatever state the worker is in
            try:
                remote.abort_rollout()
                if not remote.broken:
                    remote.send(("close",))
                    remote.receive(timeout=5.0)
            except WorkerError:
                pass
            remote.process.join(0 if remote.broken else 2)
            if remote.process.is_alive():
                remote.process.kill()  # frozen (SIGSTOP) or stuck: SIGTERM would wait for it to run
                remote.process.join(2)
        self.local.close()
        if self._affinity is not None:
            os.sched_setaffinity(0, self._affinity)  # this process may use its CPUs again
            self._affinity = None
        self.closed = True

    # -- attribute access, split by index -------------------------------------------------------
    def _split(self, indices: Any) -> tuple[list[int], list[int]]:
        idx = list(self._get_indices(indices))
        return [i for i in idx if i == 0], [i - 1 for i in idx if i > 0]

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        local, remote = self._split(indices)
        out = self.local.get_attr(attr_name, local) if local else []
        return out + [self.remotes[i].call("get_attr", attr_name)[1] for i in remote]

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        local, remote = self._split(indices)
        if local:
            self.local.set_attr(attr_name, value, local)
        for i in remote:
            self.remotes[i].call("set_attr", attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any) -> list[Any]:
        local, remote = self._split(indices)
        out = self.local.env_method(method_name, *method_args, indices=local, **method_kwargs) if local else []
        return out + [self.remotes[i].call("env_method", method_name, method_args, method_kwargs)[1] for i in remote]

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        local, remote = self._split(indices)
        out = self.local.env_is_wrapped(wrapper_class, local) if local else []
        return out + [self.remotes[i].call("is_wrapped", wrapper_class)[1] for i in remote]

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [*self.local.get_images(), *(r.call("render")[1] for r in self.remotes)]


def replay_records(venv: Any, records: list[dict[str, Any]]) -> dict[str, np.ndarray]:
    """Set ``venv._replay`` to the steps of ``records`` (one :func:`rollout` record per env, all as long), in the
    order step_wait hands them out; returns what the policy saw and chose (``collect``'s result)."""
    n_steps = len(records[0]["obs"])
    venv._replay = [
        (
            np.stack([rec["obs"][t] for rec in records]),
            np.array([rec["rewards"][t] for rec in records], dtype=np.float32),
            np.array([rec["dones"][t] for rec in records], dtype=bool),
            [rec["infos"][t] for rec in records],
            [rec["reset_infos"][t] for rec in records],
        )
        for t in range(n_steps)
    ]
    venv._replay.reverse()  # popped from the end
    chosen = {
        key: np.stack([np.asarray(rec[key], dtype=np.float32) for rec in records], axis=1)
        for key in ("actions", "values", "log_probs")
    }
    chosen["observations"] = np.stack([np.stack([rec["start_obs"], *rec["obs"][:-1]]) for rec in records], axis=1)
    return chosen


class ParallelRollouts:
    """Mixin for SB3 on-policy algorithms (PPO, TRPO): on a :class:`HybridVecEnv` or another
    :class:`RecordedReplay` env (under a VecMonitor at most), each rollout runs in every env at once
    instead of in lock-step.

    The policy does not change during a rollout, so each env can run its ``n_steps`` on its
    own with a copy of it. Lock-step stepping waits at every step for the slowest env (SUMO
    step times vary, and a reset costs several steps), and leaves the workers idle while the
    training process computes the actions. Collected here, the recorded steps then fill SB3's
    rollout buffer through SB3's own loop, written out with the policy's answers read from the
    record (:meth:`_fill_from_record`; nothing of the live policy is patched), so the buffer,
    callbacks, monitor, episode statistics and time-limit bootstrapping are SB3's.
    Other envs, wrappers that change observations (VecNormalize), gSDE and non-Box
    observations take SB3's path unchanged. The monitor sees a rollout's episodes when they
    are replayed, so its episode times advance in steps of one rollout.
    """

    def collect_rollouts(self, env: VecEnv, callback: Any, rollout_buffer: Any, n_rollout_steps: int) -> bool:
        from stable_baselines3.common.vec_env import VecMonitor

        inner = env
        while isinstance(inner, VecMonitor):
            inner = inner.venv
        if not isinstance(inner, RecordedReplay) or self.use_sde or not isinstance(self.observation_space, gym.spaces.Box):
            return super().collect_rollouts(env, callback, rollout_buffer, n_rollout_steps)
        chosen = inner.collect(self.policy, n_rollout_steps)
        try:
            return self._fill_from_record(env, callback, rollout_buffer, n_rollout_steps, chosen)
        finally:
            inner.end_replay()

    def _fill_from_record(
        self, env: VecEnv, callback: Any, rollout_buffer: Any, n_rollout_steps: int, chosen: dict[str, np.ndarray]
    ) -> bool:
        """SB3's ``OnPolicyAlgorithm.collect_rollouts`` (stable-baselines3 2.x, Box actions, no gSDE) with the
        policy's actions, values and log-probabilities read from the recorded rollout: the same buffer, callbacks,
        episode statistics and time-limit bootstrapping, as sb3-contrib's MaskablePPO writes its own loop. The env
        hands out the recorded steps (:class:`RecordedReplay`); the observations are checked against the record."""
        import torch as th
        from stable_baselines3.common.utils import obs_as_tensor

        self.policy.set_training_mode(False)
        rollout_buffer.reset()
        callback.on_rollout_start()
        low, high = self.action_space.low, self.action_space.high
        new_obs = dones = None
        for n_steps in range(n_rollout_steps):
            if not np.allclose(self._last_obs, chosen["observations"][n_steps]):
                raise RuntimeError(
                    f"parallel rollouts: the collection loop is out of step with the recorded rollout at step {n_steps}"
                )
            actions = chosen["actions"][n_steps]
            values = th.as_tensor(chosen["values"][n_steps][:, None])
            log_probs = th.as_tensor(chosen["log_probs"][n_steps])
            clipped_actions = self.policy.unscale_action(actions) if self.policy.squash_output else np.clip(actions, low, high)
            new_obs, rewards, dones, infos = env.step(clipped_actions)
            self.num_timesteps += env.num_envs
            callback.update_locals(locals())
            if not callback.on_step():
                return False
            self._update_info_buffer(infos, dones)
            for idx, done in enumerate(dones):  # a time-out bootstraps from the value of its terminal observation
                if done and infos[idx].get("terminal_observation") is not None and infos[idx].get("TimeLimit.truncated", False):
                    terminal_obs = self.policy.obs_to_tensor(infos[idx]["terminal_observation"])[0]
                    with th.no_grad():
                        rewards[idx] += self.gamma * self.policy.predict_values(terminal_obs)[0]
            rollout_buffer.add(self._last_obs, actions, rewards, self._last_episode_starts, values, log_probs)
            self._last_obs = new_obs
            self._last_episode_starts = dones
        with th.no_grad():
            values = self.policy.predict_values(obs_as_tensor(new_obs, self.device))
        rollout_buffer.compute_returns_and_advantage(last_values=values, dones=dones)
        callback.update_locals(locals())
        callback.on_rollout_end()
        return True


_PARALLEL: dict[type, type] = {}


def with_parallel_rollouts(cls: type) -> type:
    """``cls`` (an SB3 on-policy algorithm) with :class:`ParallelRollouts`, under the same name."""
    if cls not in _PARALLEL:
        _PARALLEL[cls] = type(cls.__name__, (ParallelRollouts, cls), {"__doc__": cls.__doc__})
    return _PARALLEL[cls]
