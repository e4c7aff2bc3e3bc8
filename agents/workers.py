"""The worker processes of the vector envs: the shared-memory protocol of :class:`agents.vecenv.HybridVecEnv`
(:class:`_Remote`, :func:`_worker`), and :class:`TimedSubprocVecEnv`, SB3's SubprocVecEnv whose waits end.

One error type for both: a worker that dies, or does not answer within :data:`WORKER_TIMEOUT`, is a
one-line :class:`WorkerError`.
"""

from __future__ import annotations

import os
import pickle
import select
import struct
import time
import traceback
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import SubprocVecEnv
from stable_baselines3.common.vec_env.base_vec_env import CloudpickleWrapper

from agents.fast_policy import _step_and_reset, rollout

#: A worker with no step to do for this long sleeps on its pipe instead of spinning.
SPIN_SECONDS = 0.005
#: A worker that answers nothing for this long is reported as frozen (s); a rollout gets this per 1,000 steps more.
WORKER_TIMEOUT = 60.0


class WorkerError(RuntimeError):
    """A vector-env worker died, froze, or raised: the message names its pid (one line)."""


#: Bytes of shared memory per worker for one step's pickled result.
RESULT_BYTES = 1 << 20


def _spin_until(predicate: Callable[[], bool], timeout: float) -> bool:
    """Poll ``predicate`` (yielding the CPU between polls) for up to ``timeout`` seconds."""
    deadline = time.perf_counter() + timeout
    while not predicate():
        if time.perf_counter() > deadline:
            return False
        os.sched_yield()
    return True


def _worker(conn: Any, env_fn: CloudpickleWrapper, shared: dict[str, Any], cpus: list[int] | None) -> None:
    if cpus:  # the forkserver may have been started by a pinned parent: restore its CPUs, the factory pins by rank
        os.sched_setaffinity(0, set(cpus))
    seq_in, seq_out, sleeping = shared["seq_in"], shared["seq_out"], shared["sleeping"]
    out = memoryview(shared["result"]).cast("B")
    env: gym.Env = env_fn.var()
    actions = np.frombuffer(shared["action"], dtype=np.float32).reshape(env.action_space.shape)
    done_seq = 0
    last_obs: np.ndarray | None = None  # where the next rollout starts

    def publish(payload: Any, seq: int) -> None:
        data = pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL)
        if len(data) + 8 > len(out):
            data = pickle.dumps(("error", f"step result of {len(data)} bytes exceeds the {len(out)}-byte buffer"))
        out[:8] = len(data).to_bytes(8, "little")
        out[8 : 8 + len(data)] = data
        seq_out.value = seq

    while True:
        if not _spin_until(lambda last=done_seq: seq_in.value != last, SPIN_SECONDS):
            sleeping.value = 1
            while seq_in.value == done_seq and not conn.poll(0.05):
                pass
            sleeping.value = 0
            if seq_in.value == done_seq:  # a command (or a late wake-up byte) on the pipe
                message = conn.recv()
                if message[0] == "wake":
                    continue
                if message[0] == "rollout":
                    reply = _rollout_command(env, message, last_obs, shared["abort"])
                    if reply[0] == "ok":
                        last_obs = reply[2]
                else:
                    reply = _command(env, message)
                    if message[0] == "reset" and reply[0] == "ok":
                        last_obs = reply[1]
                conn.send(reply)
                if message[0] == "close":
                    return
                continue
        seq = seq_in.value
        try:
            obs, reward, done, info, reset_info = _step_and_reset(env, actions.copy())
            last_obs = obs
            publish(("ok", obs, reward, done, info, reset_info), seq)
        except Exception:  # noqa: BLE001 - reported to the training process, which raises it
            publish(("error", traceback.format_exc()), seq)
        done_seq = seq


def _rollout_command(env: gym.Env, message: tuple, obs: np.ndarray | None, abort: Any) -> tuple:
    """("rollout", n_steps, policy bytes, torch seed) -> ("ok", record, last obs)."""
    try:
        import torch as th

        if obs is None:
            raise RuntimeError("rollout before the first reset")
        _, n_steps, blob, seed = message
        th.set_num_threads(1)
        th.manual_seed(seed)
        policy = pickle.loads(blob)
        rec, obs = rollout(env, policy, obs, n_steps, abort, seed=seed)
        return ("ok", rec, obs)
    except Exception:  # noqa: BLE001
        return ("error", traceback.format_exc())


def _command(env: gym.Env, message: tuple) -> Any:
    kind = message[0]
    try:
        if kind == "reset":
            seed, options = message[1], message[2]
            return ("ok", *env.reset(seed=seed, options=options))
        if kind == "get_attr":
            return ("ok", env.get_wrapper_attr(message[1]))
        if kind == "set_attr":
            return ("ok", setattr(env, message[1], message[2]))
        if kind == "env_method":
            return ("ok", env.get_wrapper_attr(message[1])(*message[2], **message[3]))
        if kind == "is_wrapped":
            from stable_baselines3.common.env_util import is_wrapped

            return ("ok", is_wrapped(env, message[1]))
        if kind == "render":
            return ("ok", env.render())
        if kind == "close":
            env.close()
            return ("ok", None)
        return ("error", f"unknown command {kind!r}")
    except Exception:  # noqa: BLE001
        return ("error", traceback.format_exc())


def recv_within(conn: Any, check: Callable[[], None], on_cut: Callable[[], None] = lambda: None) -> Any:
    """``conn.recv()`` that ends: the whole message read from ``conn`` (a :func:`multiprocessing.Pipe` end), with
    ``check()`` called every 0.2 s while no byte arrives; ``check`` raises to give up (the worker dead or past its
    deadline). ``conn.poll()`` is true as soon as a message's first bytes arrive, and ``conn.recv()`` then blocks
    until its last: on a worker stopped half-way through a reply (frozen, or SIGSTOPped with Ctrl-C) it never
    returns. This reads the same length-prefixed frame as multiprocessing's Connection (``!i`` size, or -1 and a
    ``!Q`` size), each read waited for with ``select``. An EOF is EOFError. A message given up on (``check`` raised,
    an EOF, Ctrl-C) after its first bytes were read leaves the pipe out of step: ``on_cut()`` is called before the
    exception goes on, so that the caller never reads from that pipe again (``_Remote.broken``)."""
    fd = conn.fileno()
    got = 0

    def read(n: int) -> bytes:
        nonlocal got
        buf = bytearray()
        while len(buf) < n:
            if not select.select([fd], [], [], 0.2)[0]:
                check()
                continue
            chunk = os.read(fd, n - len(buf))
            if not chunk:
                raise EOFError("the worker's end of the pipe closed")
            buf += chunk
            got += len(chunk)
        return bytes(buf)

    try:
        (size,) = struct.unpack("!i", read(4))
        if size == -1:
            (size,) = struct.unpack("!Q", read(8))
        data = read(size)
    except BaseException:
        if got:
            on_cut()
        raise
    return pickle.loads(data)


class _Remote:
    """The training process's handle on one worker."""

    def __init__(self, ctx: Any, env_fn: Callable[[], gym.Env], action_size: int, cpus: list[int] | None):
        self.shared = {
            "seq_in": ctx.RawValue("q", 0),
            "seq_out": ctx.RawValue("q", 0),
            "sleeping": ctx.RawValue("b", 0),
            "abort": ctx.RawValue("b", 0),
            "action": ctx.RawArray("f", action_size),
            "result": ctx.RawArray("b", RESULT_BYTES),
        }
        self.conn, child = ctx.Pipe()
        self.process = ctx.Process(target=_worker, args=(child, CloudpickleWrapper(env_fn), self.shared, cpus), daemon=True)
        self.process.start()
        child.close()
        self.actions = np.frombuffer(self.shared["action"], dtype=np.float32)
        self.result = memoryview(self.shared["result"]).cast("B")
        self.seq = 0
        self.rollout_pending = False
        self.broken = False
        """The worker failed to answer, or a message to it was cut short: it is only killed, never talked to."""

    def step_async(self, action: np.ndarray) -> None:
        self.actions[:] = np.asarray(action, dtype=np.float32).ravel()
        self.seq += 1
        self.shared["seq_in"].value = self.seq
        if self.shared["sleeping"].value:
            self.send(("wake",))

    def step_wait(self) -> tuple:
        seq_out = self.shared["seq_out"]
        deadline = time.monotonic() + WORKER_TIMEOUT
        while not _spin_until(lambda: seq_out.value == self.seq, 1.0):
            self._check_alive(deadline)
        n = int.from_bytes(self.result[:8], "little")
        payload = pickle.loads(self.result[8 : 8 + n])
        return _unwrap(payload, self.process.pid)[1:]

    def died(self) -> WorkerError:
        self.process.join(1)
        return WorkerError(f"vector-env worker {self.process.pid} died (exit code {self.process.exitcode})")

    def _check_alive(self, deadline: float) -> None:
        if not self.process.is_alive():
            self.broken = True
            raise self.died()
        if time.monotonic() > deadline:
            self.broken = True
            raise WorkerError(f"vector-env worker {self.process.pid} did not answer within {WORKER_TIMEOUT:g} s (frozen?)")

    def send(self, message: tuple) -> None:
        try:
            self.conn.send(message)
        except (BrokenPipeError, ConnectionResetError, EOFError, OSError):
            self.broken = True
            raise self.died() from None
        except BaseException:  # Ctrl-C during a send that blocked on a full pipe: the message is cut
            self.broken = True
            raise

    def receive(self, timeout: float = WORKER_TIMEOUT) -> tuple:
        """The worker's next reply, waiting at most ``timeout`` seconds; a dead or frozen worker is a WorkerError."""
        deadline = time.monotonic() + timeout
        try:
            return recv_within(self.conn, lambda: self._check_alive(deadline), on_cut=self._cut)
        except (EOFError, ConnectionResetError, BrokenPipeError, OSError):
            self.broken = True
            raise self.died() from None

    def _cut(self) -> None:
        self.broken = True

    def call(self, *message: Any) -> Any:
        self.send(message)
        return _unwrap(self.receive(), self.process.pid)

    def start_rollout(self, n_steps: int, blob: bytes, seed: int) -> None:
        self.send(("rollout", n_steps, blob, seed))
        self.rollout_pending = True
        self.rollout_timeout = WORKER_TIMEOUT * (1 + n_steps / 1000)

    def finish_rollout(self) -> dict[str, Any]:
        self.rollout_pending = False
        return _unwrap(self.receive(self.rollout_timeout), self.process.pid)[1]

    def abort_rollout(self) -> None:
        """End a rollout in flight (the training process stopped waiting for it) and drop its result."""
        if self.rollout_pending:
            self.rollout_pending = False
            if self.broken:
                return
            self.shared["abort"].value = 1
            try:
                self.receive(timeout=5.0)
            except WorkerError:  # the worker is gone or frozen: nothing to drop
                pass
            self.shared["abort"].value = 0


def _unwrap(payload: tuple, pid: int) -> tuple:
    if payload[0] == "error":
        raise WorkerError(f"in vector-env worker {pid}: {payload[1]}")
    return payload


class TimedSubprocVecEnv(SubprocVecEnv):
    """SB3's SubprocVecEnv whose waits end: a worker that dies or does not answer within :data:`WORKER_TIMEOUT`
    is a one-line :class:`WorkerError` (SB3's own would wait for ever on a frozen one, or raise EOFError from
    deep inside), and close() returns within seconds."""

    def _receive(self, index: int) -> Any:
        remote, process = self.remotes[index], self.processes[index]
        deadline = time.monotonic() + WORKER_TIMEOUT

        def check() -> None:
            if not process.is_alive():
                raise EOFError
            if time.monotonic() > deadline:
                raise WorkerError(f"vector-env worker {process.pid} did not answer within {WORKER_TIMEOUT:g} s (frozen?)")

        try:
            return recv_within(remote, check)
        except (EOFError, ConnectionResetError, BrokenPipeError, OSError):
            pass
        process.join(1)
        raise WorkerError(f"vector-env worker {process.pid} died (exit code {process.exitcode})")

    def step_async(self, actions: np.ndarray) -> None:
        try:
            super().step_async(actions)
        except (BrokenPipeError, ConnectionResetError, EOFError, OSError):
            raise self._died() from None

    def _died(self) -> WorkerError:
        dead = [p for p in self.processes if not p.is_alive()]
        process = dead[0] if dead else self.processes[0]
        process.join(1)
        return WorkerError(f"vector-env worker {process.pid} died (exit code {process.exitcode})")

    def step_wait(self) -> Any:
        from stable_baselines3.common.vec_env.subproc_vec_env import _stack_obs

        results = [self._receive(i) for i in range(len(self.remotes))]
        self.waiting = False
        obs, rews, dones, infos, self.reset_infos = zip(*results, strict=True)
        return _stack_obs(obs, self.observation_space), np.stack(rews), np.stack(dones), infos

    def reset(self) -> Any:
        from stable_baselines3.common.vec_env.subproc_vec_env import _stack_obs

        try:
            for env_idx, remote in enumerate(self.remotes):
                remote.send(("reset", (self._seeds[env_idx], self._options[env_idx])))
        except (BrokenPipeError, ConnectionResetError, EOFError, OSError):
            raise self._died() from None
        results = [self._receive(i) for i in range(len(self.remotes))]
        obs, self.reset_infos = zip(*results, strict=True)
        self._reset_seeds()
        self._reset_options()
        return _stack_obs(obs, self.observation_space)

    def close(self) -> None:
        if self.closed:
            return
        for remote in self.remotes:
            try:
                remote.send(("close", None))
            except (BrokenPipeError, ConnectionResetError, EOFError, OSError):
                pass
        for process in self.processes:
            process.join(3)
            if process.is_alive():
                process.kill()
                process.join(2)
        self.closed = True
