"""Training on many automated vehicles of one SUMO simulation: :class:`SlotVecEnv`, an SB3 VecEnv with a slot per AV.

Each slot of a :class:`sumo_env.multi.MultiEgoSim` is one env of the VecEnv, behind its own copy of the training
wrappers (safety layer, driving-score objective, intervention cost, Lagrangian cost: :func:`agents.envs.wrap`), so
every slot is trained exactly as a single-ego env would be. The wrappers see the slot through :class:`SlotView`, a
``gym.Env`` whose ``step`` and ``reset`` hand over what the shared simulation gave; the action each slot sends to
the simulation is its wrappers' (:func:`sent_action`: the safety layer's inspection), computed for every slot
before the one simulation step.

**Idle slots are no samples.** For PPO and TRPO (:class:`agents.vecenv.ParallelRollouts`), :meth:`SlotVecEnv.collect`
runs the rollout itself, one batched policy forward for all running slots per control step, and records for every
slot only the steps it acted in: a slot whose episode ended is idle until its new vehicle enters, and the
transition that ended the episode is completed by the new episode's first observation (the auto-reset observation
SB3 expects), so the idle steps between them appear nowhere. Each slot's record is a column of the rollout buffer;
a slot whose column is full before the others' keeps driving, and those steps open its next rollout's column
(taken with the previous policy: PPO's ratio is to the policy that acted, as its clipping expects).

The lock-step ``step_async``/``step_wait`` (SB3's own collection, other algorithms) cannot wait for a slot's
next vehicle: a done row carries its terminal observation (also in ``info["terminal_observation"]``), the slot's
rows until its next episode starts are placeholders (zero observation, reward 0, not done, ``info["idle"]``), and
the row of the step it starts in holds the new episode's first observation (``info["started"]``). A learner that
stored those rows would learn from them, so ``train`` refuses ``--egos`` > 1 for DDPG.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from agents.envs import wrap
from agents.vecenv import RecordedReplay
from sumo_env.errors import UsageError
from sumo_env.multi import MultiEgoSim, check_egos

#: Wrappers that pass the action on unchanged (their ``step`` only rescores); the safety layer's is its inspection.
_PASS_THROUGH = ("DrivingScoreReward", "InterventionCost", "LagrangianCost")


class SlotView(gym.Env[np.ndarray, np.ndarray]):
    """Slot ``index`` of a :class:`~sumo_env.multi.MultiEgoSim` as the innermost env of its wrappers: ``reset`` and
    ``step`` return the result :class:`SlotVecEnv` put here from the shared simulation's step."""

    def __init__(self, sim: MultiEgoSim, index: int):
        self.sim, self.index = sim, index
        self.config = sim.config
        self.observation_space = sim.observation_space
        self.action_space = sim.action_space
        self.pending: tuple | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        if self.pending is None or len(self.pending) != 2:
            raise UsageError("a slot starts its episodes when its vehicle enters the shared simulation (SlotVecEnv)")
        result, self.pending = self.pending, None
        return result

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        if self.pending is None or len(self.pending) != 5:
            raise UsageError("a slot steps with the shared simulation (SlotVecEnv.step)")
        result, self.pending = self.pending, None
        return result

    @property
    def last_frame(self) -> Any:
        return self.sim.slots[self.index].last


def sent_action(env: gym.Env, action: np.ndarray) -> np.ndarray:
    """The action ``env`` (a chain of training wrappers) would send its innermost env for ``action``."""
    from agents.safety import SafetyLayer

    while isinstance(env, gym.Wrapper):
        if isinstance(env, SafetyLayer):
            action = env.inspect(action)[0]
        elif type(env).__name__ not in _PASS_THROUGH:
            raise UsageError(f"wrapper {type(env).__name__} may change the action: a slot cannot tell what it sends")
        env = env.env
    return action


class SlotVecEnv(RecordedReplay, VecEnv):
    """One :class:`~sumo_env.multi.MultiEgoSim` as an SB3 VecEnv, a slot per env (module docstring).

    ``env_options`` are the env's; ``wrappers`` the keywords of :func:`agents.envs.wrap`. SubprocVecEnv's contract:
    auto-reset per slot, ``terminal_observation`` and ``TimeLimit.truncated`` in the info of a done step,
    ``reset_infos``, a seed applied at the next :meth:`reset` (the whole simulation's: slot 0's seed)."""

    def __init__(
        self,
        egos: int,
        scenario: Any,
        env_options: dict[str, Any] | None = None,
        layout: str = "shared",
        tile_demand: tuple[float, ...] = (),
        **wrappers: Any,
    ):
        self.sim = MultiEgoSim(check_egos(egos), layout=layout, tile_demand=tile_demand, scenario=scenario, **(env_options or {}))
        self.views = [SlotView(self.sim, i) for i in range(self.sim.egos)]
        self.envs = [wrap(view, **wrappers) for view in self.views]
        super().__init__(self.sim.egos, self.sim.observation_space, self.sim.action_space)
        self._obs = np.zeros((self.num_envs, *self.observation_space.shape), dtype=np.float32)
        self._actions: np.ndarray | None = None
        self._carry: list[list[tuple]] = [[] for _ in range(self.num_envs)]
        self._open: dict[int, tuple] = {}  # slot -> the transition that ended its episode, until the next one starts
        self._replay: list[tuple] | None = None
        self.closed = False

    # -- the shared simulation, one control step ------------------------------------------------------
    def _start(self, i: int, start: Any) -> tuple[np.ndarray, dict]:
        self.views[i].pending = (start.obs, start.info)
        obs, info = self.envs[i].reset()
        self._obs[i] = obs
        return obs, info

    def _sim_step(self, actions: dict[int, np.ndarray]) -> tuple[dict[int, tuple], dict[int, tuple]]:
        """Step the simulation with the running slots' ``actions``: ({slot: (obs, reward, done, info)},
        {slot: (obs, reset info)} of the slots whose new episode began)."""
        sent = {i: sent_action(self.envs[i], a) for i, a in actions.items()}
        steps, starts = self.sim.step(sent)
        done_steps: dict[int, tuple] = {}
        for i, step in steps.items():
            self.views[i].pending = (step.obs, step.reward, step.terminated, step.truncated, step.info)
            obs, reward, terminated, truncated, info = self.envs[i].step(actions[i])
            done = bool(terminated or truncated)
            info["TimeLimit.truncated"] = bool(truncated and not terminated)
            if done:
                info["terminal_observation"] = obs
            self._obs[i] = obs
            done_steps[i] = (obs, float(reward), done, info)
        return done_steps, {i: self._start(i, start) for i, start in starts.items()}

    def reset(self) -> np.ndarray:
        seed = self._seeds[0] if self._seeds and self._seeds[0] is not None else None
        starts = self.sim.reset(seed)
        self.reset_infos = [{} for _ in range(self.num_envs)]
        for i, start in starts.items():
            _obs, self.reset_infos[i] = self._start(i, start)
        self._carry = [[] for _ in range(self.num_envs)]
        self._open.clear()
        self._reset_seeds()
        self._reset_options()
        return self._obs.copy()

    # -- lock-step (placeholder rows for idle slots) -----------------------------------------------------
    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self) -> Any:
        if self._replay is not None:
            return self._replay_step()
        running = self.sim.running
        steps, starts = self._sim_step({i: self._actions[i] for i in running})
        obs = np.zeros_like(self._obs)
        rewards = np.zeros(self.num_envs, dtype=np.float32)
        dones = np.zeros(self.num_envs, dtype=bool)
        infos: list[dict] = [{"idle": True} for _ in range(self.num_envs)]
        for i, (o, reward, done, info) in steps.items():
            obs[i], rewards[i], dones[i], infos[i] = o, reward, done, info
        for i, (o, info) in starts.items():
            self.reset_infos[i] = info
            if i not in steps:  # an idle slot's new episode: its first observation on a placeholder row
                infos[i] = {"idle": True, "started": True}
            obs[i] = o
        return obs, rewards, dones, infos

    # -- whole rollouts, idle steps left out (ParallelRollouts) --------------------------------------------
    def collect(self, policy: Any, n_steps: int) -> dict[str, np.ndarray]:
        """Run the simulation until every slot has ``n_steps`` steps it acted in (module docstring); the steps are
        then handed out by step_wait, in order, to SB3's collection loop. Returns what the policy saw and chose:
        observations (n_steps, n_envs, ...), actions (n_steps, n_envs, dim), values and log_probs (n_steps, n_envs)."""
        import torch as th

        from agents.vecenv import replay_records

        seed = int(th.randint(0, 2**31 - 1, (1,)).item())  # from the algorithm's seeded torch stream
        return replay_records(self, self.record(policy, n_steps, seed))

    def record(self, policy: Any, n_steps: int, seed: int) -> list[dict[str, Any]]:
        """:meth:`collect`'s rollout, one record per slot (:func:`agents.vecenv.rollout`'s layout), actions drawn
        from a generator seeded with ``seed``."""
        import torch as th

        from agents.vecenv import FastPolicy

        fast = FastPolicy(policy, seed) if FastPolicy.supports(policy) else None
        policy.set_training_mode(False)
        low, high = self.action_space.low, self.action_space.high
        columns = [self._carry[i][:n_steps] for i in range(self.num_envs)]
        self._carry = [self._carry[i][n_steps:] for i in range(self.num_envs)]
        # where each column goes on: its first carried step, the step still waiting for its slot's next episode, or
        # the running slot's observation (each the observation after the last step handed out)
        start_obs = [
            col[0][0] if col else self._open[i][0] if i in self._open else self._obs[i].copy() for i, col in enumerate(columns)
        ]
        while min(len(col) for col in columns) < n_steps:
            running = self.sim.running
            before = {i: self._obs[i].copy() for i in running}
            batch = np.stack([before[i] for i in running]) if running else None
            if not running:  # every slot waits for its vehicle to enter
                actions = values = log_probs = np.zeros(0)
            elif fast is not None:
                actions, values, log_probs = fast.batch(batch)
            else:
                from stable_baselines3.common.utils import obs_as_tensor

                with th.no_grad():
                    a, v, lp = policy(obs_as_tensor(batch, policy.device))
                actions, values, log_probs = a.cpu().numpy(), v.cpu().numpy()[:, 0], lp.cpu().numpy()
            chosen = {i: k for k, i in enumerate(running)}
            clipped = {
                i: (policy.unscale_action(actions[k]) if policy.squash_output else np.clip(actions[k], low, high))
                for i, k in chosen.items()
            }
            steps, starts = self._sim_step(clipped)
            for i, (obs, reward, done, info) in steps.items():
                k = chosen[i]
                record = [before[i], actions[k], float(values[k]), float(log_probs[k]), obs, reward, done, info, {}]
                if done:  # completed when the slot's next episode starts
                    self._open[i] = record
                else:
                    self._append(columns, i, record, n_steps)
            for i, (obs, info) in starts.items():
                record = self._open.pop(i, None)
                if record is not None:
                    record[4], record[8] = obs, info  # the auto-reset observation and its reset info
                    self._append(columns, i, record, n_steps)
        return [_as_rollout(col, start) for col, start in zip(columns, start_obs, strict=True)]

    def _append(self, columns: list[list], i: int, record: list, n_steps: int) -> None:
        (columns[i] if len(columns[i]) < n_steps else self._carry[i]).append(tuple(record))

    # -- the rest of the VecEnv interface ---------------------------------------------------------------
    def close(self) -> None:
        if not self.closed:
            self.sim.close()
            self.closed = True

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        return [self.envs[i].get_wrapper_attr(attr_name) for i in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        for i in self._get_indices(indices):
            setattr(self.envs[i], attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any) -> list[Any]:
        return [self.envs[i].get_wrapper_attr(method_name)(*method_args, **method_kwargs) for i in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        from stable_baselines3.common.env_util import is_wrapped

        return [is_wrapped(self.envs[i], wrapper_class) for i in self._get_indices(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [None] * self.num_envs


def _as_rollout(column: list[tuple], start: np.ndarray) -> dict[str, Any]:
    """A slot's column of recorded steps in :func:`agents.vecenv.rollout`'s record layout."""
    keys = (None, "actions", "values", "log_probs", "obs", "rewards", "dones", "infos", "reset_infos")  # [0]: obs before
    rec: dict[str, Any] = {key: [step[k] for step in column] for k, key in enumerate(keys) if key is not None}
    rec["start_obs"] = start
    return rec


def _shard_worker(conn: Any, egos: int, scenario: Any, env_options: dict, wrappers: dict, rank: int) -> None:
    """A worker process holding one simulation's :class:`SlotVecEnv` (shard ``rank`` of a :class:`SlotShards`)."""
    import pickle
    import signal
    import traceback

    from agents.envs import _limit_threads, _pin

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the training process's to handle
    _limit_threads()
    _pin(rank)
    try:
        venv = SlotVecEnv(egos, scenario, env_options, **wrappers)
    except Exception:  # noqa: BLE001 - reported to the training process
        conn.send(("error", traceback.format_exc()))
        return
    conn.send(("ok", None))
    while True:
        try:
            command, *payload = conn.recv()
        except (EOFError, OSError):
            return
        try:
            if command == "reset":
                venv._seeds = [payload[0]] * venv.num_envs
                result: Any = (venv.reset(), venv.reset_infos)
            elif command == "record":
                import torch as th

                n_steps, blob, seed = payload
                th.set_num_threads(1)
                result = venv.record(pickle.loads(blob), n_steps, seed)
            elif command == "step":
                result = (*venv.step(payload[0]), venv.reset_infos)
            elif command == "get_attr":
                result = venv.get_attr(payload[0])
            elif command == "set_attr":
                result = venv.set_attr(payload[0], payload[1])
            elif command == "close":
                venv.close()
                conn.send(("ok", None))
                return
            else:
                raise UsageError(f"unknown command {command!r}")
            conn.send(("ok", result))
        except Exception:  # noqa: BLE001
            conn.send(("error", traceback.format_exc()))


class SlotShards(RecordedReplay, VecEnv):
    """``shards`` simulations of ``egos`` slots each, as one VecEnv of ``shards x egos`` envs: shard 0 in this
    process, the others in worker processes (one libsumo simulation per process), each pinned to its own CPU as
    HybridVecEnv's are. PPO/TRPO rollouts run in every shard at once (:meth:`collect`); lock-step steps go to
    every shard in turn. ``train --egos K --n-envs P`` builds it."""

    def __init__(
        self,
        shards: int,
        egos: int,
        scenario: Any,
        env_options: dict[str, Any] | None = None,
        start_method: str = "forkserver",
        layout: str = "shared",
        **wrappers: Any,
    ):
        wrappers = {**wrappers, "layout": layout}
        import multiprocessing as mp
        import os

        self._affinity = os.sched_getaffinity(0) if hasattr(os, "sched_setaffinity") else None
        self.local = SlotVecEnv(egos, scenario, env_options, **wrappers)
        ctx = mp.get_context(start_method if start_method in mp.get_all_start_methods() else None)
        self.conns, self.processes = [], []
        try:
            for rank in range(1, shards):
                conn, child = ctx.Pipe()
                process = ctx.Process(
                    target=_shard_worker, args=(child, egos, scenario, dict(env_options or {}), wrappers, rank), daemon=True
                )
                process.start()
                child.close()
                self.conns.append(conn)
                self.processes.append(process)
            for i in range(len(self.conns)):
                self._receive(i)
        except BaseException:
            self.close()
            raise
        if self._affinity is not None:
            os.sched_setaffinity(0, {sorted(self._affinity)[0]})  # shard k pins itself to CPU k
        self.egos = egos
        super().__init__(shards * egos, self.local.observation_space, self.local.action_space)
        self._replay: list[tuple] | None = None
        self.closed = False

    def _receive(self, i: int, timeout: float | None = None) -> Any:
        import time

        from agents.workers import WORKER_TIMEOUT, WorkerError

        conn, process = self.conns[i], self.processes[i]
        deadline = time.monotonic() + (timeout or WORKER_TIMEOUT)
        try:
            while not conn.poll(0.2):
                if not process.is_alive():
                    raise EOFError
                if time.monotonic() > deadline:
                    raise WorkerError(f"slot worker {process.pid} did not answer within {timeout or WORKER_TIMEOUT:g} s")
            status, result = conn.recv()
        except (EOFError, ConnectionResetError, BrokenPipeError, OSError):
            process.join(1)
            raise WorkerError(f"slot worker {process.pid} died (exit code {process.exitcode})") from None
        if status == "error":
            raise WorkerError(f"in slot worker {process.pid}: {result}")
        return result

    def _call(self, *message: Any) -> list[Any]:
        for conn in self.conns:
            conn.send(message)
        return [self._receive(i) for i in range(len(self.conns))]

    def reset(self) -> np.ndarray:
        seeds = [self._seeds[k * self.egos] if self._seeds else None for k in range(len(self.conns) + 1)]
        for conn, seed in zip(self.conns, seeds[1:], strict=True):
            conn.send(("reset", seed))
        self.local._seeds = [seeds[0]] * self.egos
        obs = [self.local.reset()]
        self.reset_infos = list(self.local.reset_infos)
        for i in range(len(self.conns)):
            shard_obs, infos = self._receive(i)
            obs.append(shard_obs)
            self.reset_infos += infos
        self._reset_seeds()
        self._reset_options()
        return np.concatenate(obs)

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self) -> Any:
        if self._replay is not None:
            return self._replay_step()
        k = self.egos
        for i, conn in enumerate(self.conns, 1):
            conn.send(("step", self._actions[i * k : (i + 1) * k]))
        obs, rewards, dones, infos = self.local.step(self._actions[:k])
        parts = [(obs, rewards, dones, list(infos), self.local.reset_infos)]
        parts += [self._receive(i) for i in range(len(self.conns))]
        self.reset_infos = [info for part in parts for info in part[4]]
        return (
            np.concatenate([p[0] for p in parts]),
            np.concatenate([p[1] for p in parts]),
            np.concatenate([p[2] for p in parts]),
            [info for part in parts for info in part[3]],
        )

    def collect(self, policy: Any, n_steps: int) -> dict[str, np.ndarray]:
        """:meth:`SlotVecEnv.collect` in every shard at once: the workers on a copy of the policy."""
        import pickle

        import torch as th

        from agents.vecenv import replay_records
        from agents.workers import WORKER_TIMEOUT

        seeds = th.randint(0, 2**31 - 1, (len(self.conns) + 1,)).tolist()
        blob = pickle.dumps(policy, protocol=pickle.HIGHEST_PROTOCOL)
        for conn, seed in zip(self.conns, seeds[1:], strict=True):
            conn.send(("record", n_steps, blob, seed))
        records = self.local.record(policy, n_steps, seeds[0])
        for i in range(len(self.conns)):
            records += self._receive(i, timeout=WORKER_TIMEOUT * (1 + n_steps / 100))
        return replay_records(self, records)

    def close(self) -> None:
        import os

        if getattr(self, "closed", False):
            return
        for i, conn in enumerate(self.conns):
            try:
                conn.send(("close",))
                self._receive(i, timeout=5.0)
            except Exception:  # noqa: BLE001 - a dead or frozen worker is killed below
                pass
        for process in self.processes:
            process.join(2)
            if process.is_alive():
                process.kill()
                process.join(2)
        self.local.close()
        if self._affinity is not None:
            os.sched_setaffinity(0, self._affinity)
        self.closed = True

    def _shard_of(self, indices: Any) -> list[tuple[int, int]]:
        return [(i // self.egos, i % self.egos) for i in self._get_indices(indices)]

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        values = [self.local.get_attr(attr_name), *self._call("get_attr", attr_name)]
        return [values[shard][slot] for shard, slot in self._shard_of(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        if indices is not None:
            raise UsageError("SlotShards.set_attr sets an attribute of every slot (indices=None)")
        self.local.set_attr(attr_name, value)
        self._call("set_attr", attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any) -> list[Any]:
        raise UsageError("SlotShards.env_method: call methods on one shard's SlotVecEnv")

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        flags = self.local.env_is_wrapped(wrapper_class)
        return [flags[slot] for _shard, slot in self._shard_of(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [None] * self.num_envs
