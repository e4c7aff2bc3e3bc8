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
"""

from __future__ import annotations

import multiprocessing as mp
import os
import pickle
import time
import traceback
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv
from stable_baselines3.common.vec_env.base_vec_env import CloudpickleWrapper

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


def _step_and_reset(env: gym.Env, action: np.ndarray) -> tuple[np.ndarray, float, bool, dict, dict]:
    """One step with SubprocVecEnv's auto-reset: (obs, reward, done, info, reset_info)."""
    obs, reward, terminated, truncated, info = env.step(action)
    done = terminated or truncated
    info["TimeLimit.truncated"] = truncated and not terminated
    reset_info: dict[str, Any] = {}  # read by the training process on done steps only
    if done:
        info["terminal_observation"] = obs
        obs, reset_info = env.reset()
    return obs, float(reward), done, info, reset_info


class FastPolicy:
    """An SB3 ActorCriticPolicy's sampling forward (MLP, diagonal Gaussian) in numpy.

    For the small MLPs of this task a torch forward per env step costs several times what the
    env step does (tensor creation, autograd bookkeeping, dispatch); the same arithmetic in
    numpy on float32 arrays is about ten times faster, and gives the same mean, value and
    log-probability to float32 rounding (tested against SB3's own collection, and against
    ``evaluate_actions`` on the actions it sampled: values and log-probabilities). Noise comes
    from a numpy generator seeded from the algorithm's torch stream, so a seed still fixes
    every rollout. Policies of another shape fall back to torch (:func:`rollout`).
    """

    def __init__(self, policy: Any, seed: int):
        import torch as th

        def layers(module: Any) -> list[tuple[np.ndarray, np.ndarray] | str]:
            out: list[tuple[np.ndarray, np.ndarray] | str] = []
            for m in module:
                if isinstance(m, th.nn.Linear):
                    out.append((m.weight.detach().cpu().numpy().T.copy(), m.bias.detach().cpu().numpy().copy()))
                else:
                    out.append(type(m).__name__)
            return out

        self.pi = layers(policy.mlp_extractor.policy_net)
        self.vf = layers(policy.mlp_extractor.value_net)
        self.action = (policy.action_net.weight.detach().numpy().T.copy(), policy.action_net.bias.detach().numpy().copy())
        self.value = (policy.value_net.weight.detach().numpy().T.copy(), policy.value_net.bias.detach().numpy().copy())
        self.log_std = policy.log_std.detach().numpy().astype(np.float32).copy()
        self.std = np.exp(self.log_std)
        self.log_norm = float(np.sum(self.log_std) + 0.5 * len(self.log_std) * np.log(2 * np.pi))
        self.rng = np.random.default_rng(seed)

    @staticmethod
    def supports(policy: Any) -> bool:
        import torch as th
        from stable_baselines3.common.distributions import DiagGaussianDistribution
        from stable_baselines3.common.torch_layers import FlattenExtractor

        extractor = getattr(policy, "mlp_extractor", None)
        nets = (getattr(extractor, "policy_net", None), getattr(extractor, "value_net", None))
        simple = all(
            isinstance(n, th.nn.Sequential) and all(isinstance(m, th.nn.Linear | th.nn.Tanh | th.nn.ReLU) for m in n)
            for n in nets
        )
        gaussian = isinstance(policy.action_dist, DiagGaussianDistribution)
        return (
            simple
            and gaussian
            and isinstance(getattr(policy, "features_extractor", None), FlattenExtractor)
            and getattr(policy, "share_features_extractor", False)
            and not policy.use_sde
            and not policy.squash_output
        )

    @staticmethod
    def _forward(x: np.ndarray, layers: list) -> np.ndarray:
        for layer in layers:
            if layer == "Tanh":
                x = np.tanh(x)
            elif layer == "ReLU":
                x = np.maximum(x, 0.0)
            else:
                x = x @ layer[0] + layer[1]
        return x

    def batch(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(actions, values, log-probabilities) sampled for a batch of observations, one forward for all."""
        x = np.asarray(obs, dtype=np.float32).reshape(len(obs), -1)
        mean = self._forward(self._forward(x, self.pi), [self.action])
        values = self._forward(self._forward(x, self.vf), [self.value])[:, 0]
        noise = self.rng.standard_normal(mean.shape).astype(np.float32)
        actions = mean + self.std * noise
        log_probs = -0.5 * np.sum(noise * noise, axis=1) - self.log_norm
        return actions.astype(np.float32), values, log_probs

    def __call__(self, obs: np.ndarray) -> tuple[np.ndarray, float, float]:
        x = np.asarray(obs, dtype=np.float32).reshape(-1)
        mean = self._forward(self._forward(x, self.pi), [self.action])
        value = float(self._forward(self._forward(x, self.vf), [self.value])[0])
        noise = self.rng.standard_normal(mean.shape).astype(np.float32)
        action = mean + self.std * noise
        log_prob = float(-0.5 * np.sum(noise * noise) - self.log_norm)
        return action.astype(np.float32), value, log_prob


def rollout(
    env: gym.Env, policy: Any, obs: np.ndarray, n_steps: int, abort: Any = None, seed: int | None = None
) -> tuple[dict[str, Any], np.ndarray]:
    """``n_steps`` of ``policy`` (an SB3 ActorCriticPolicy) on one env from ``obs``, recorded as
    SB3's OnPolicyAlgorithm.collect_rollouts would see them; returns (record, last obs).

    Actions are sampled (by :class:`FastPolicy` with ``seed`` where the policy allows it, else
    by the policy itself on torch's stream) and clipped (or unscaled) as collect_rollouts does;
    ``abort`` (a shared flag) ends the rollout early when the training process closes the env.
    """
    import torch as th
    from stable_baselines3.common.utils import obs_as_tensor

    low, high = env.action_space.low, env.action_space.high
    rec: dict[str, list] = {
        key: [] for key in ("obs", "rewards", "dones", "infos", "reset_infos", "actions", "values", "log_probs")
    }
    rec["start_obs"] = obs
    policy.set_training_mode(False)
    fast = FastPolicy(policy, seed) if seed is not None and FastPolicy.supports(policy) else None
    for _ in range(n_steps):
        if abort is not None and abort.value:
            break
        if fast is not None:
            action, value, log_prob = fast(obs)
        else:
            with th.no_grad():
                actions, values, log_probs = policy(obs_as_tensor(obs[None], policy.device))
            action, value, log_prob = actions.cpu().numpy()[0], float(values[0, 0]), float(log_probs[0])
        clipped = policy.unscale_action(action) if policy.squash_output else np.clip(action, low, high)
        rec["actions"].append(action)
        rec["values"].append(value)
        rec["log_probs"].append(log_prob)
        obs, reward, done, info, reset_info = _step_and_reset(env, clipped)
        for key, value in (("obs", obs), ("rewards", reward), ("dones", done), ("infos", info), ("reset_infos", reset_info)):
            rec[key].append(value)
    return rec, obs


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
            while not self.conn.poll(0.2):
                self._check_alive(deadline)
            return self.conn.recv()
        except (EOFError, ConnectionResetError, BrokenPipeError, OSError):
            self.broken = True
            raise self.died() from None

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
        self.local._seeds, self.local._options = self._seeds[:1], self._options[:1]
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
    training process computes the actions. Collected here, the recorded steps are then fed
    through SB3's own collect_rollouts (its policy call answered from the record), so the
    buffer, callbacks, monitor, episode statistics and time-limit bootstrapping are SB3's.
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
        expected = iter(range(n_rollout_steps))
        policy = self.policy

        def replayed_forward(obs: Any, deterministic: bool = False) -> tuple:
            import torch as th

            t = next(expected)
            if not np.allclose(obs.cpu().numpy(), chosen["observations"][t]):
                raise RuntimeError(f"parallel rollouts: the collection loop is out of step with the recorded rollout at step {t}")
            return (
                th.as_tensor(chosen["actions"][t]),
                th.as_tensor(chosen["values"][t][:, None]),
                th.as_tensor(chosen["log_probs"][t]),
            )

        policy.forward = replayed_forward  # what SB3's loop calls as self.policy(obs)
        try:
            return super().collect_rollouts(env, callback, rollout_buffer, n_rollout_steps)
        finally:
            del policy.forward
            inner.end_replay()


_PARALLEL: dict[type, type] = {}


def with_parallel_rollouts(cls: type) -> type:
    """``cls`` (an SB3 on-policy algorithm) with :class:`ParallelRollouts`, under the same name."""
    if cls not in _PARALLEL:
        _PARALLEL[cls] = type(cls.__name__, (ParallelRollouts, cls), {"__doc__": cls.__doc__})
    return _PARALLEL[cls]


class TimedSubprocVecEnv(SubprocVecEnv):
    """SB3's SubprocVecEnv whose waits end: a worker that dies or does not answer within :data:`WORKER_TIMEOUT`
    is a one-line :class:`WorkerError` (SB3's own would wait for ever on a frozen one, or raise EOFError from
    deep inside), and close() returns within seconds."""

    def _receive(self, index: int) -> Any:
        remote, process = self.remotes[index], self.processes[index]
        deadline = time.monotonic() + WORKER_TIMEOUT
        try:
            while not remote.poll(0.2):
                if not process.is_alive():
                    break
                if time.monotonic() > deadline:
                    raise WorkerError(f"vector-env worker {process.pid} did not answer within {WORKER_TIMEOUT:g} s (frozen?)")
            return remote.recv()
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
