"""The project's benchmark: simulation and env speed, measured side by side in one run.

Figures (each the median of ``--repeats`` runs, on the same scenario and traffic):

* raw libsumo ``simulationStep`` rate (SUMO stepping the same traffic, ego under SUMO's
  own control, nothing read),
* the env's rate through traci instead of libsumo,
* the env's rate in simulation steps per second, driven by the scripted lane follower,
  resets excluded: at the default control period (0.5 s = 5 simulation steps per env
  step) and in the strict case of one simulation step per env step,
* their ratios to the raw rate (target >= 0.8 at the default control period),
* median ``reset()`` time without a seed (restore a saved traffic state, insert the ego;
  target < 10 ms) and with a seed (restart SUMO and warm up),
* the highway backend's env step rate and stock highway-env ``roundabout-v0`` (continuous
  action, same simulation and policy frequencies) with their mean vehicle counts, and the
  ratios: highway backend / stock (target >= 3) and SUMO env / stock in simulated seconds
  per wall-clock second (target >= 25),
* the env's step rate with ``render_mode=None``, with ``"rgb_array"`` but ``render()``
  never called (rendering off must cost nothing), and rendering every step,
* the ceiling of two CPUs: one env alone in one process against two envs in two independent
  processes at once (nothing shared, nothing sent),
* vector-env throughput with 1..N envs (one libsumo each; target 2 >= 1.7x one on 2 cores):
  SB3's SubprocVecEnv and this project's HybridVecEnv (env 0 in the training process), and
  each worker's peak memory,
* PPO rollout collection with the policy in the loop (env steps per second, no updates):
  one env in this process, two envs in a HybridVecEnv stepped in lock-step (SB3's loop), and
  the same two envs collecting their rollouts in parallel (agents.vecenv.ParallelRollouts,
  train's path for PPO and TRPO); repeats interleaved, ratios per repeat (target 2 >= 1.7x one),
* PPO training throughput (env steps per second, updates included) on both backends,
* many automated vehicles in one SUMO simulation (``--egos`` slots, :mod:`sumo_env.multi`, shared and tiled)
  against the single-ego env, in the same repeats: transitions per second with random actions (resets
  included), and PPO training with ``train --egos``'s path against 1 env (the same rollout length in all),
* evaluation: wall seconds for 100 test episodes of a 64x64 MLP policy on SUMO on one core
  (a few episodes timed and scaled; target < 60 s).

Prints a table; ``--json PATH`` also writes the figures.

Usage::

    python -m tools.bench --scenario roundabout --steps 2000 --repeats 5 --json bench.json
"""

from __future__ import annotations

import argparse
import json
import platform
import re
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym

import sumo_env
from sumo_env.controllers import LaneFollower


def _median_ratio(a: list[float], b: list[float]) -> float:
    """The median of the per-repeat ratios a / b (figures measured side by side, repeat by repeat)."""
    return statistics.median(x / y for x, y in zip(a, b, strict=True))


def _timed_steps(
    env: gym.Env, seed: int, steps: int, policy: Any = None, render: bool = False, probe: Any = None
) -> tuple[float, list[float]]:
    """(env steps per second inside ``env.step`` (and ``render``), probe readings), after ``reset(seed)``.

    ``policy`` (default: the lane follower) picks the actions outside the timed part;
    episodes that end are reset (untimed); ``probe(env)`` is read after every step.
    """
    policy = policy or LaneFollower(env.unwrapped.config)
    obs, _ = env.reset(seed=seed)
    n, busy, readings = 0, 0.0, []
    while n < steps:
        action, _ = policy.predict(obs)
        t0 = time.perf_counter()
        obs, _, terminated, truncated, _ = env.step(action)
        if render:
            env.render()
        busy += time.perf_counter() - t0
        n += 1
        if probe is not None:
            readings.append(probe(env))
        if terminated or truncated:
            obs, _ = env.reset()
    return n / busy, readings


def _episode_rates(env: gym.Env, controller: LaneFollower, seeds: list[int], steps: int) -> tuple[float, float]:
    """(raw simulationStep rate, env simulated-step rate), alternating on the same seeds.

    Raw: after ``reset(seed)`` SUMO alone steps the same traffic with the ego inserted and
    driven by SUMO's own model until it arrives. Env: after the same ``reset(seed)`` the
    lane follower drives through ``env.step``; only the time inside ``env.step`` counts,
    and each env step counts as ``substeps`` simulation steps.
    """
    base = env.unwrapped
    substeps = base.config.substeps
    raw_rates, env_rates = [], []
    for seed in seeds:
        env.reset(seed=seed)
        t0 = time.perf_counter()
        n = base.backend.step_bare(steps)
        raw_rates.append(n / (time.perf_counter() - t0))
        rate, _ = _timed_steps(env, seed, -(-steps // substeps), controller)
        env_rates.append(rate * substeps)
    return statistics.median(raw_rates), statistics.median(env_rates)


def bench_sumo(scenario: str, steps: int, repeats: int, resets: int) -> dict[str, float]:
    """Raw libsumo vs env step rates and reset times; one libsumo env at a time."""
    seeds = list(range(repeats))
    results: dict[str, float] = {}
    for label, period in (("default", None), ("strict", 0.1)):
        options = {} if period is None else {"control_period": period}
        env = gym.make(sumo_env.ENV_ID, scenario=scenario, disable_env_checker=True, **options)
        controller = LaneFollower(env.unwrapped.config)
        raw, stepped = _episode_rates(env, controller, seeds, steps)
        results[f"raw_libsumo_steps_per_s_{label}"] = raw
        results[f"env_sim_steps_per_s_{label}"] = stepped
        results[f"env_to_raw_ratio_{label}"] = stepped / raw
        results[f"env_steps_per_s_{label}"] = stepped / env.unwrapped.config.substeps
        if label == "default":
            results["control_period_default_s"] = env.unwrapped.config.control_period
            reset_times = []
            for _ in range(resets):
                t0 = time.perf_counter()
                env.reset()
                reset_times.append(time.perf_counter() - t0)
            seeded = []
            for s in range(max(3, resets // 10)):
                t0 = time.perf_counter()
                env.reset(seed=1000 + s)
                seeded.append(time.perf_counter() - t0)
            results["reset_ms_median"] = 1000 * statistics.median(reset_times)
            results["seeded_reset_ms_median"] = 1000 * statistics.median(seeded)
        env.close()
    return results


def bench_traci(scenario: str, steps: int, repeats: int) -> dict[str, float]:
    """The env's step rate through traci (socket) against libsumo, side by side: each repeat runs the same seed and
    driver through both, one after the other, and the figure is the median of the per-repeat ratios, so a machine
    that is busier in one phase of the benchmark than in another does not decide it."""
    traci = gym.make(sumo_env.ENV_ID, scenario=scenario, sumo_interface="traci", disable_env_checker=True)
    libsumo = gym.make(sumo_env.ENV_ID, scenario=scenario, disable_env_checker=True)
    rates: dict[str, list[float]] = {"traci": [], "libsumo": []}
    try:
        for seed in range(repeats):
            rates["traci"].append(_timed_steps(traci, seed, steps)[0])
            rates["libsumo"].append(_timed_steps(libsumo, seed, steps)[0])
    finally:
        traci.close()
        libsumo.close()
    return {
        "env_traci_steps_per_s": statistics.median(rates["traci"]),
        "env_libsumo_beside_traci_steps_per_s": statistics.median(rates["libsumo"]),
        "libsumo_to_traci_ratio": _median_ratio(rates["libsumo"], rates["traci"]),
    }


def bench_highway(scenario: str, steps: int, repeats: int, demand_scale: float = 1.0) -> dict[str, float]:
    """Our highway backend vs stock highway-env roundabout-v0, same frequencies (10 Hz sim, 2 Hz policy).

    Stock: highway-env's RoundaboutEnv with ContinuousAction, its Kinematics observation and
    rewards, patched only where it crashes (``_rewards`` compares an array action with ints).
    Both run the same fixed action; mean vehicle counts are reported beside the rates, since
    the stock env spawns 5 vehicles once while ours keeps the SUMO scenario's inflow.
    """
    import numpy as np
    from highway_env.envs.roundabout_env import RoundaboutEnv

    class StockRoundabout(RoundaboutEnv):
        def _rewards(self, action):  # the one fix: highway-env 1.12.1 crashes here with ContinuousAction
            rewards = super()._rewards(0)
            rewards["lane_change_reward"] = False
            return rewards

    ours = gym.make(sumo_env.ENV_ID, backend="highway", scenario=scenario, demand_scale=demand_scale, disable_env_checker=True)
    controller = LaneFollower(ours.unwrapped.config)
    period = ours.unwrapped.config.control_period
    stock = StockRoundabout(
        config={
            "action": {"type": "ContinuousAction"},
            "simulation_frequency": round(1 / ours.unwrapped.config.step_length),
            "policy_frequency": round(1 / period),
            "duration": 1e9,
        }
    )
    ours_rates, stock_rates, ours_counts, stock_counts = [], [], [], []
    action = np.array([0.1, 0.0], dtype=np.float32)
    for seed in range(repeats):
        rate, counts = _timed_steps(ours, seed, steps, controller, probe=lambda e: e.unwrapped.backend.vehicle_count())
        ours_rates.append(rate)
        ours_counts.append(statistics.fmean(counts))
        stock.reset(seed=seed)
        n, busy, counts = 0, 0.0, []
        while n < steps:
            t0 = time.perf_counter()
            _, _, terminated, truncated, _ = stock.step(action)
            busy += time.perf_counter() - t0
            counts.append(len(stock.road.vehicles))
            n += 1
            if terminated or truncated:
                stock.reset()
        stock_rates.append(n / busy)
        stock_counts.append(statistics.fmean(counts))
    ours.close()
    stock.close()
    rate, stock_rate = statistics.median(ours_rates), statistics.median(stock_rates)
    return {
        "highway_env_steps_per_s": rate,
        "highway_vehicles_mean": statistics.fmean(ours_counts),
        "stock_highway_env_steps_per_s": stock_rate,
        "stock_vehicles_mean": statistics.fmean(stock_counts),
        "highway_to_stock_ratio": rate / stock_rate,
        "stock_sim_s_per_s": stock_rate * period,
    }


def bench_render(scenario: str, steps: int, repeats: int) -> dict[str, float]:
    """Env step rate with render_mode None, with "rgb_array" but never rendered, and rendering every step.

    The three modes alternate within each repeat, on the same seed, so they meet the same
    traffic and the same machine load.
    """
    modes = (("none", None, False), ("rgb_idle", "rgb_array", False), ("rgb_every_step", "rgb_array", True))
    rates: dict[str, list[float]] = {label: [] for label, _, _ in modes}
    for seed in range(repeats):
        for label, mode, draw in modes:
            env = gym.make(sumo_env.ENV_ID, scenario=scenario, render_mode=mode, disable_env_checker=True)
            rates[label].append(_timed_steps(env, seed, steps, render=draw)[0])
            env.close()
    none, idle, every = (statistics.median(rates[k]) for k in ("none", "rgb_idle", "rgb_every_step"))
    return {
        "render_none_steps_per_s": none,
        "render_idle_steps_per_s": idle,
        "render_idle_to_none_ratio": idle / none,
        "render_every_step_steps_per_s": every,
    }


def _peak_rss_mib(pid: int) -> float:
    """Peak resident memory of a process (VmHWM), MiB."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def bench_vec(scenario: str, workers: list[int], steps: int, repeats: int) -> dict[str, float]:
    """Vector-env throughput with 1..N envs, random actions: SB3's SubprocVecEnv (one worker per env)
    and agents.vecenv.HybridVecEnv (env 0 in this process, the others in workers); every env and
    the bench process pinned to a CPU each. Each kind's ratios are to its own 1-env figure, and the
    hybrid's also to the in-process env (its 1-env case is exactly that)."""
    import numpy as np
    from stable_baselines3.common.vec_env import SubprocVecEnv

    from agents.envs import env_factory
    from agents.vecenv import HybridVecEnv

    results: dict[str, float] = {}
    for kind, cls in (("vec", SubprocVecEnv), ("hybrid", HybridVecEnv)):
        for n in workers:
            venv = cls([env_factory("sumo", scenario, {}, rank=i) for i in range(n)])
            venv.seed(0)
            venv.reset()
            rng = np.random.default_rng(0)
            rates = []
            for _ in range(repeats):
                t0 = time.perf_counter()
                for _ in range(steps):
                    venv.step(rng.uniform(-1, 1, size=(n, 2)).astype(np.float32))
                rates.append(n * steps / (time.perf_counter() - t0))
            results[f"{kind}_{n}_workers_steps_per_s"] = statistics.median(rates)
            procs = venv.processes
            if procs:
                results[f"{kind}_{n}_workers_peak_mib_per_worker"] = statistics.fmean(_peak_rss_mib(p.pid) for p in procs)
            venv.close()  # HybridVecEnv.close also gives this process its CPUs back
        if 1 in workers:
            for n in workers:
                if n > 1:
                    results[f"{kind}_{n}_to_1_ratio"] = (
                        results[f"{kind}_{n}_workers_steps_per_s"] / results[f"{kind}_1_workers_steps_per_s"]
                    )
    return results


def _in_processes(target: Any, args: list[tuple]) -> list[float]:
    """``target(*a, start, out)`` for every ``a``, each in its own process, all at once (they
    pass the ``start`` barrier together before their timed part); the numbers they put on ``out``."""
    import multiprocessing as mp

    ctx = mp.get_context("forkserver")
    start, out = ctx.Barrier(len(args)), ctx.Queue()
    procs = [ctx.Process(target=target, args=(*a, start, out)) for a in args]
    for proc in procs:
        proc.start()
    results = [out.get(timeout=600) for _ in procs]
    for proc in procs:
        proc.join()
    return results


def _independent_env(scenario: str, rank: int, steps: int, start: Any, out: Any) -> None:
    """One env alone in its own process (pinned to CPU ``rank``): random-action steps, elapsed time to ``out``."""
    import numpy as np

    from agents.envs import env_factory

    env = env_factory("sumo", scenario, {}, rank=rank)()
    env.reset(seed=rank)
    rng = np.random.default_rng(rank)
    start.wait()
    t0 = time.perf_counter()
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 2).astype(np.float32))
        if terminated or truncated:
            env.reset()
    out.put(time.perf_counter() - t0)
    env.close()


def bench_ceiling(scenario: str, steps: int, repeats: int) -> dict[str, float]:
    """What two cores give at best: one env alone in one process, then two envs in two
    independent processes at once (no messages between them), random actions; repeats
    interleaved, the ratio the median of per-repeat ratios. The vector envs' ratios are
    read against it: the host lends this VM its two CPUs unevenly over time."""
    alone, pair = [], []
    for _ in range(repeats):
        for n, rates in ((1, alone), (2, pair)):
            elapsed = _in_processes(_independent_env, [(scenario, rank, steps) for rank in range(n)])
            rates.append(n * steps / max(elapsed))
    return {
        "ceiling_1_process_steps_per_s": statistics.median(alone),
        "ceiling_2_processes_steps_per_s": statistics.median(pair),
        "ceiling_2_to_1_ratio": _median_ratio(pair, alone),
    }


def _collect_rate(kind: str, scenario: str, steps: int, seed: int, rank: int = 0, start: Any = None) -> float:
    """Env steps per second of one timed PPO rollout collection (after a warm-up one) of ``kind``:
    "1_env" (DummyVecEnv, env pinned by ``rank`` when in a worker process), "2_lockstep" or
    "2_parallel" (HybridVecEnv). ``start``: a barrier passed after the warm-up. Through ``learn``, with the
    algorithm's ``collect_rollouts`` timed whole (the parallel rollouts run the envs before SB3's rollout callbacks
    are called, so a callback would time the replay only): the update between the two rollouts is not timed."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    from agents.envs import env_factory
    from agents.vecenv import HybridVecEnv, with_parallel_rollouts

    torch.set_num_threads(1)
    if kind == "1_env":
        cls, venv = PPO, DummyVecEnv([env_factory("sumo", scenario, {}, rank=rank)])
    else:
        cls = with_parallel_rollouts(PPO) if kind == "2_parallel" else PPO
        venv = HybridVecEnv([env_factory("sumo", scenario, {}, rank=i) for i in range(2)])
    times: list[float] = []

    class Timed(cls):  # type: ignore[misc, valid-type]
        def collect_rollouts(self, *args: Any, **kwargs: Any) -> bool:
            if times and start is not None:  # the second rollout is the timed one
                start.wait()
            t0 = time.perf_counter()
            result = super().collect_rollouts(*args, **kwargs)
            times.append(time.perf_counter() - t0)
            return result

    try:
        venv.seed(seed)
        n_steps = steps // venv.num_envs
        model = Timed("MlpPolicy", venv, n_steps=n_steps, policy_kwargs={"net_arch": [64, 64]}, seed=seed, device="cpu")
        model.learn(2 * n_steps * venv.num_envs)  # a warm-up rollout, then the timed one
        return n_steps * venv.num_envs / times[1]
    finally:
        venv.close()


def _independent_collect(scenario: str, steps: int, seed: int, rank: int, start: Any, out: Any) -> None:
    out.put(_collect_rate("1_env", scenario, steps, seed, rank=rank, start=start))


def bench_collect(scenario: str, steps: int, repeats: int) -> dict[str, float]:
    """PPO's rollout collection alone (policy forward in the loop, no update), env steps per second:
    1 env in-process; 2 envs in a HybridVecEnv, lock-step; the same 2 envs, parallel rollouts;
    and the ceiling: the 1-env collection in two independent processes at once (pinned to a CPU
    each, nothing sent between them; steps/s summed over both). The four run in turn in each
    repeat, so slow moments of the machine fall on all of them; each ratio is the median of
    per-repeat ratios."""
    rates: dict[str, list[float]] = {kind: [] for kind in ("1_env", "2_lockstep", "2_parallel", "2_independent")}
    for repeat in range(repeats):
        for kind in ("1_env", "2_lockstep", "2_parallel"):
            rates[kind].append(_collect_rate(kind, scenario, steps, repeat))
        halves = [(scenario, steps // 2, repeat, rank) for rank in range(2)]
        rates["2_independent"].append(sum(_in_processes(_independent_collect, halves)))
    results = {f"collect_{kind}_steps_per_s": statistics.median(r) for kind, r in rates.items()}
    for kind in ("2_lockstep", "2_parallel", "2_independent"):
        results[f"collect_{kind}_to_1_ratio"] = _median_ratio(rates[kind], rates["1_env"])
    results["collect_2_parallel_to_independent_ratio"] = statistics.median(
        a / b for a, b in zip(rates["2_parallel"], rates["2_independent"], strict=True)
    )
    return results


def _ppo_rate(
    backend: str,
    scenario: str,
    steps: int,
    n_envs: int,
    seed: int,
    n_steps: int = 512,
    batch_size: int = 64,
    stock: bool = False,
    warm: bool = False,
) -> float:
    """Env steps per second of ``steps`` of PPO training (updates included), the way ``train`` runs
    it: HybridVecEnv (env 0 in this process) with parallel rollouts, for 1 env too, ``n_steps``
    env steps a rollout in all; ``stock``: SB3's own PPO on the bare env (1 env), for reference."""
    from stable_baselines3 import PPO

    from agents.envs import env_factory
    from agents.vecenv import HybridVecEnv, with_parallel_rollouts

    if stock:
        cls, env = PPO, gym.make(sumo_env.ENV_ID, backend=backend, scenario=scenario, disable_env_checker=True)
    else:
        cls, env = with_parallel_rollouts(PPO), HybridVecEnv([env_factory(backend, scenario, {}, rank=i) for i in range(n_envs)])
    try:
        model = cls(
            "MlpPolicy",
            env,
            n_steps=n_steps // n_envs,
            batch_size=batch_size,
            policy_kwargs={"net_arch": [64, 64]},
            seed=seed,
            device="cpu",
        )
        return _timed_learn(model, steps, n_steps, warm)
    finally:
        env.close()


def _timed_learn(model: Any, steps: int, rollout: int, warm: bool) -> float:
    """Env steps per second of ``model.learn(steps)``; ``warm``: after one untimed rollout (the first reset's
    warm-up of the traffic, and of every copy of a tiled network, is then outside the timing)."""
    if warm:
        model.learn(rollout)
        t0 = time.perf_counter()
        model.learn(steps, reset_num_timesteps=False)
    else:
        t0 = time.perf_counter()
        model.learn(steps)
    return steps / (time.perf_counter() - t0)


def _env_rate(backend: str, scenario: str, steps: int, seed: int) -> float:
    """Env steps per second of the env alone (random actions, auto-reset) through a 1-env
    HybridVecEnv: the denominator of PPO's share of the env's own rate."""
    import numpy as np

    from agents.envs import env_factory
    from agents.vecenv import HybridVecEnv

    venv = HybridVecEnv([env_factory(backend, scenario, {}, rank=0)])
    try:
        venv.seed(seed)
        venv.reset()
        rng = np.random.default_rng(seed)
        actions = rng.uniform(-1, 1, size=(steps, 1, 2)).astype(np.float32)
        t0 = time.perf_counter()
        for action in actions:
            venv.step(action)
        return steps / (time.perf_counter() - t0)
    finally:
        venv.close()


def bench_ppo(scenario: str, steps: int, repeats: int) -> dict[str, float]:
    """PPO training throughput (env steps per second, updates included) on SUMO, train's path: 1 env
    and 2 envs (HybridVecEnv, parallel rollouts) with the default update (512-step rollouts,
    minibatch 64, 10 epochs), 1 and 2 envs with teacher.yml's update (4096-step rollouts, minibatch 256),
    SB3's stock PPO on the bare env, and the env alone, in turn in each of ``repeats`` repeats
    (ratios: medians of per-repeat ratios); the highway backend once, 1 env."""
    import torch

    torch.set_num_threads(1)
    rates: dict[str, list[float]] = {k: [] for k in ("env", "one", "two", "one_256", "two_256", "stock")}
    for repeat in range(repeats):
        rates["env"].append(_env_rate("sumo", scenario, steps, repeat))
        rates["one"].append(_ppo_rate("sumo", scenario, steps, 1, repeat))
        rates["two"].append(_ppo_rate("sumo", scenario, steps, 2, repeat))
        rates["one_256"].append(_ppo_rate("sumo", scenario, steps, 1, repeat, n_steps=min(steps, 4096), batch_size=256))
        rates["two_256"].append(_ppo_rate("sumo", scenario, steps, 2, repeat, n_steps=min(steps, 4096), batch_size=256))
        rates["stock"].append(_ppo_rate("sumo", scenario, steps, 1, repeat, stock=True))

    def ratio(a: str, b: str) -> float:
        return _median_ratio(rates[a], rates[b])

    return {
        "ppo_env_alone_steps_per_s": statistics.median(rates["env"]),
        "ppo_sumo_steps_per_s": statistics.median(rates["one"]),
        "ppo_sumo_to_env_ratio": ratio("one", "env"),
        "ppo_sumo_2_envs_steps_per_s": statistics.median(rates["two"]),
        "ppo_sumo_2_to_1_ratio": ratio("two", "one"),
        "ppo_sumo_batch256_steps_per_s": statistics.median(rates["one_256"]),
        "ppo_sumo_batch256_to_env_ratio": ratio("one_256", "env"),
        "ppo_sumo_batch256_2_envs_steps_per_s": statistics.median(rates["two_256"]),
        "ppo_sumo_batch256_2_to_1_ratio": ratio("two_256", "one_256"),
        "ppo_sumo_stock_steps_per_s": statistics.median(rates["stock"]),
        "ppo_sumo_to_stock_ratio": ratio("one", "stock"),
        "ppo_highway_steps_per_s": _ppo_rate("highway", "roundabout", steps, 1, 0),
    }


def _random_transitions(scenario: str, steps: int, seed: int, egos: int, layout: str = "shared") -> float:
    """Transitions per wall-second with random actions, resets included: the single-ego env (``egos`` 0) or
    ``egos`` slots of one simulation in ``layout`` (:class:`sumo_env.multi.MultiEgoSim`; idle slots give none)."""
    import numpy as np

    from sumo_env.multi import MultiEgoSim

    rng = np.random.default_rng(seed)
    if not egos:
        env = gym.make(sumo_env.ENV_ID, scenario=scenario, disable_env_checker=True)
        try:
            env.reset(seed=seed)
            t0 = time.perf_counter()
            for _ in range(steps):
                _, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 2).astype(np.float32))
                if terminated or truncated:
                    env.reset()
            return steps / (time.perf_counter() - t0)
        finally:
            env.close()
    with MultiEgoSim(egos, layout=layout, scenario=scenario) as sim:
        sim.reset(seed=seed)
        n, t0 = 0, time.perf_counter()
        while n < steps:
            done, _started = sim.step({i: rng.uniform(-1, 1, 2).astype(np.float32) for i in sim.running})
            n += len(done)
        return n / (time.perf_counter() - t0)


def _ppo_slots_rate(
    scenario: str, steps: int, seed: int, egos: int, n_steps: int = 2048, batch_size: int = 256, layout: str = "shared"
) -> float:
    """Env steps per second of PPO training (updates included) on ``egos`` slots of one simulation (train
    --egos), ``n_steps`` a rollout in all, as :func:`_ppo_rate` measures the single-ego env."""
    from stable_baselines3 import PPO

    from agents.slots import SlotVecEnv
    from agents.vecenv import with_parallel_rollouts

    venv = SlotVecEnv(egos, scenario, layout=layout)
    try:
        venv.seed(seed)
        model = with_parallel_rollouts(PPO)(
            "MlpPolicy",
            venv,
            n_steps=n_steps // egos,
            batch_size=batch_size,
            policy_kwargs={"net_arch": [64, 64]},
            seed=seed,
            device="cpu",
        )
        return _timed_learn(model, steps, n_steps, warm=True)
    finally:
        venv.close()


def bench_slots(scenario: str, steps: int, repeats: int, egos: int) -> dict[str, float]:
    """Many automated vehicles in one simulation against the single-ego env, in the same repeats (ratios: medians
    of per-repeat ratios): transitions per second with random actions, and PPO training (2048-step rollouts in
    all, minibatch 256, timed after one rollout) with ``egos`` slots against 1 env on train's path."""
    import torch

    torch.set_num_threads(1)
    rates: dict[str, list[float]] = {k: [] for k in ("one", "many", "tiled", "ppo_one", "ppo_many", "ppo_tiled")}
    rollout = min(steps, 2048) // egos * egos
    for repeat in range(repeats):
        rates["one"].append(_random_transitions(scenario, steps, repeat, 0))
        rates["many"].append(_random_transitions(scenario, steps, repeat, egos))
        rates["tiled"].append(_random_transitions(scenario, steps, repeat, egos, layout="tiled"))
        rates["ppo_one"].append(_ppo_rate("sumo", scenario, steps, 1, repeat, n_steps=rollout, batch_size=256, warm=True))
        rates["ppo_many"].append(_ppo_slots_rate(scenario, steps, repeat, egos, n_steps=rollout))
        rates["ppo_tiled"].append(_ppo_slots_rate(scenario, steps, repeat, egos, n_steps=rollout, layout="tiled"))

    def ratio(a: str, b: str) -> float:
        return _median_ratio(rates[a], rates[b])

    return {
        "slots_egos": float(egos),
        "slots_one_transitions_per_s": statistics.median(rates["one"]),
        "slots_many_transitions_per_s": statistics.median(rates["many"]),
        "slots_many_to_one_ratio": ratio("many", "one"),
        "slots_ppo_one_steps_per_s": statistics.median(rates["ppo_one"]),
        "slots_ppo_many_steps_per_s": statistics.median(rates["ppo_many"]),
        "slots_ppo_many_to_one_ratio": ratio("ppo_many", "ppo_one"),
        "slots_tiled_transitions_per_s": statistics.median(rates["tiled"]),
        "slots_tiled_to_one_ratio": ratio("tiled", "one"),
        "slots_ppo_tiled_steps_per_s": statistics.median(rates["ppo_tiled"]),
        "slots_ppo_tiled_to_one_ratio": ratio("ppo_tiled", "ppo_one"),
    }


@dataclass(frozen=True)
class Figure:
    """One row of the benchmark's table: the benchmark that measures it (``bench_<name>``), its label, its key in
    the results, its unit and its target ("" where it has none; ``>= x``, ``> x``, ``<= x``, ``< x`` or ``~x``,
    within 10%)."""

    bench: str
    label: str
    key: str
    unit: str
    target: str = ""

    def met(self, value: float) -> str:
        """ "yes" or "no" against the target, "" without one."""
        if not self.target:
            return ""
        op, number = re.fullmatch(r"(>=|>|<=|<|~) ?([0-9.]+)", self.target).groups()
        bound = float(number)
        ok = {
            ">=": value >= bound,
            ">": value > bound,
            "<=": value <= bound,
            "<": value < bound,
            "~": abs(value - bound) <= 0.1 * abs(bound),
        }[op]
        return "yes" if ok else "no"


class BenchError(RuntimeError):
    """A benchmark that ran did not produce one of its figures (a row would silently vanish from the table)."""


ROWS: list[Figure] = [
    Figure("sumo", "raw libsumo simulationStep (ego inserted)", "raw_libsumo_steps_per_s_default", "steps/s"),
    Figure("sumo", "env, default control period 0.5 s", "env_sim_steps_per_s_default", "sim steps/s"),
    Figure("sumo", "env / raw, default control period", "env_to_raw_ratio_default", "ratio", ">= 0.8"),
    Figure("sumo", "raw libsumo simulationStep (same, 2nd run)", "raw_libsumo_steps_per_s_strict", "steps/s"),
    Figure("sumo", "env, control period 0.1 s (1 sim step per env step)", "env_sim_steps_per_s_strict", "sim steps/s"),
    Figure("sumo", "env / raw, 1 sim step per env step", "env_to_raw_ratio_strict", "ratio"),
    Figure("traci", "env step via traci, default control period", "env_traci_steps_per_s", "env steps/s"),
    Figure("traci", "  the same seeds via libsumo, side by side", "env_libsumo_beside_traci_steps_per_s", "env steps/s"),
    Figure("traci", "  libsumo / traci (per-repeat ratio)", "libsumo_to_traci_ratio", "ratio"),
    Figure("sumo", "env step via libsumo, default control period", "env_steps_per_s_default", "env steps/s"),
    Figure("sumo", "reset (restore state + insert ego)", "reset_ms_median", "ms", "< 10"),
    Figure("sumo", "seeded reset (restart SUMO + warm-up)", "seeded_reset_ms_median", "ms"),
    Figure("highway", "highway backend env step (10 Hz sim, 2 Hz policy)", "highway_env_steps_per_s", "steps/s"),
    Figure("highway", "  its mean vehicle count", "highway_vehicles_mean", "vehicles"),
    Figure("highway", "stock highway-env roundabout-v0, continuous, same Hz", "stock_highway_env_steps_per_s", "steps/s"),
    Figure("highway", "  its mean vehicle count", "stock_vehicles_mean", "vehicles"),
    Figure("highway", "highway backend / stock highway-env", "highway_to_stock_ratio", "ratio", ">= 3"),
    Figure("highway", "highway backend, demand thinned to the stock count", "highway_env_steps_per_s_light", "steps/s"),
    Figure("highway", "  its mean vehicle count", "highway_vehicles_mean_light", "vehicles"),
    Figure("highway", "  / stock highway-env", "highway_to_stock_ratio_light", "ratio", ">= 3"),
    Figure("highway", "SUMO env / stock highway-env, simulated s per wall s", "sumo_to_stock_sim_time_ratio", "ratio", ">= 25"),
    Figure("ceiling", "ceiling: 1 env alone in 1 process (random actions)", "ceiling_1_process_steps_per_s", "steps/s"),
    Figure("ceiling", "ceiling: 2 envs in 2 independent processes", "ceiling_2_processes_steps_per_s", "steps/s"),
    Figure("ceiling", "  2 / 1 (what the two CPUs give at best)", "ceiling_2_to_1_ratio", "ratio"),
    Figure("vec", "SubprocVecEnv, 1 worker (random actions)", "vec_1_workers_steps_per_s", "steps/s"),
    Figure("vec", "SubprocVecEnv, 2 workers", "vec_2_workers_steps_per_s", "steps/s"),
    Figure("vec", "  2 workers / 1 worker", "vec_2_to_1_ratio", "ratio", ">= 1.7"),
    Figure("vec", "  peak memory per worker (2 workers)", "vec_2_workers_peak_mib_per_worker", "MiB", "<= 500"),
    Figure("vec", "HybridVecEnv, 1 env (in this process)", "hybrid_1_workers_steps_per_s", "steps/s"),
    Figure("vec", "HybridVecEnv, 2 envs (this process + 1 worker)", "hybrid_2_workers_steps_per_s", "steps/s"),
    Figure("vec", "  2 envs / 1 env", "hybrid_2_to_1_ratio", "ratio", ">= 1.7"),
    Figure("vec", "  2 envs / SubprocVecEnv 1 worker", "hybrid_2_to_vec_1_ratio", "ratio"),
    Figure("collect", "PPO rollout collection (policy in the loop), 1 env", "collect_1_env_steps_per_s", "env steps/s"),
    Figure("collect", "  2 envs (HybridVecEnv), lock-step", "collect_2_lockstep_steps_per_s", "env steps/s"),
    Figure("collect", "    / 1 env", "collect_2_lockstep_to_1_ratio", "ratio"),
    Figure(
        "collect", "  2 envs (HybridVecEnv), parallel rollouts (train's path)", "collect_2_parallel_steps_per_s", "env steps/s"
    ),
    Figure("collect", "    / 1 env", "collect_2_parallel_to_1_ratio", "ratio", ">= 1.7"),
    Figure("collect", "  ceiling: 1 env in each of 2 independent processes", "collect_2_independent_steps_per_s", "env steps/s"),
    Figure("collect", "    / 1 env", "collect_2_independent_to_1_ratio", "ratio"),
    Figure("collect", "  parallel rollouts / ceiling", "collect_2_parallel_to_independent_ratio", "ratio"),
    Figure(
        "ppo",
        "the env alone, 1 env (random actions; same repeats as the PPO figures)",
        "ppo_env_alone_steps_per_s",
        "env steps/s",
    ),
    Figure(
        "ppo", "PPO training, SUMO, 1 env (train's path; 512-step rollouts, minibatch 64)", "ppo_sumo_steps_per_s", "env steps/s"
    ),
    Figure("ppo", "  / the env alone", "ppo_sumo_to_env_ratio", "ratio", ">= 0.6"),
    Figure(
        "ppo",
        "PPO training, SUMO backend, 2 envs (HybridVecEnv, parallel rollouts)",
        "ppo_sumo_2_envs_steps_per_s",
        "env steps/s",
    ),
    Figure("ppo", "  2 envs / 1 env", "ppo_sumo_2_to_1_ratio", "ratio", ">= 1.7"),
    Figure(
        "ppo", "PPO, 1 env, teacher.yml's update (4096-step rollouts, batch 256)", "ppo_sumo_batch256_steps_per_s", "env steps/s"
    ),
    Figure("ppo", "  / the env alone", "ppo_sumo_batch256_to_env_ratio", "ratio", ">= 0.6"),
    Figure("ppo", "PPO, 2 envs, teacher.yml's update", "ppo_sumo_batch256_2_envs_steps_per_s", "env steps/s"),
    Figure("ppo", "  2 envs / 1 env", "ppo_sumo_batch256_2_to_1_ratio", "ratio", ">= 1.7"),
    Figure("ppo", "SB3's stock PPO, 1 bare env (reference)", "ppo_sumo_stock_steps_per_s", "env steps/s"),
    Figure("ppo", "  train's path / stock", "ppo_sumo_to_stock_ratio", "ratio"),
    Figure("ppo", "PPO training, highway backend, 1 env", "ppo_highway_steps_per_s", "env steps/s"),
    Figure("slots", "single-ego env, random actions, resets included", "slots_one_transitions_per_s", "transitions/s"),
    Figure(
        "slots",
        "K slots in one SUMO simulation (shared traffic), random actions",
        "slots_many_transitions_per_s",
        "transitions/s",
    ),
    Figure("slots", "  (K)", "slots_egos", "slots"),
    Figure("slots", "  K slots / single-ego env", "slots_many_to_one_ratio", "ratio", ">= 4"),
    Figure(
        "slots", "K slots, tiled (one copy of the network each), random actions", "slots_tiled_transitions_per_s", "transitions/s"
    ),
    Figure("slots", "  tiled / single-ego env", "slots_tiled_to_one_ratio", "ratio", ">= 2"),
    Figure("slots", "PPO training, 1 env (2048-step rollouts, minibatch 256)", "slots_ppo_one_steps_per_s", "env steps/s"),
    Figure("slots", "PPO training, K shared slots (train --egos K, same update)", "slots_ppo_many_steps_per_s", "env steps/s"),
    Figure("slots", "  K shared slots / 1 env", "slots_ppo_many_to_one_ratio", "ratio"),
    Figure("slots", "PPO training, K tiled slots (train --egos K --layout tiled)", "slots_ppo_tiled_steps_per_s", "env steps/s"),
    Figure("slots", "  K tiled slots / 1 env", "slots_ppo_tiled_to_one_ratio", "ratio"),
    Figure("evaluate", "evaluation: 100 test episodes of a 64x64 MLP on SUMO, one core", "eval_100_episodes_s", "s", "< 60"),
    Figure("evaluate", "  its env steps per second", "eval_steps_per_s", "steps/s"),
    Figure("render", "SUMO env step, render_mode None", "render_none_steps_per_s", "steps/s"),
    Figure("render", "SUMO env step, render_mode rgb_array, render() not called", "render_idle_steps_per_s", "steps/s"),
    Figure("render", "  / render_mode None", "render_idle_to_none_ratio", "ratio", "~1"),
    Figure("render", "SUMO env step + render() every step", "render_every_step_steps_per_s", "steps/s"),
]


def bench_evaluate(scenario: str, episodes: int) -> dict[str, float]:
    """Wall time of ``episodes`` test episodes of a fresh 64x64 PPO policy on SUMO, one core, scaled to 100."""
    import os

    import torch
    from stable_baselines3 import PPO

    from agents import seeds
    from agents.envs import make_env
    from agents.evaluate import run_episodes

    if hasattr(os, "sched_setaffinity"):
        affinity = os.sched_getaffinity(0)
        os.sched_setaffinity(0, {min(affinity)})
    torch.set_num_threads(1)
    env = make_env("sumo", scenario)
    try:
        model = PPO("MlpPolicy", env, policy_kwargs={"net_arch": [64, 64]}, device="cpu", seed=0)
        started = time.perf_counter()
        records, _, _ = run_episodes(
            env, model, lambda k: seeds.test_seed(0, k), episodes, deterministic=True, progress=False, out=Path(".")
        )
        wall = time.perf_counter() - started
    finally:
        env.close()
        if hasattr(os, "sched_setaffinity"):
            os.sched_setaffinity(0, affinity)
    steps = sum(r.steps for r in records)
    return {"eval_100_episodes_s": wall * 100 / episodes, "eval_steps_per_s": steps / wall}


def metadata(args: argparse.Namespace) -> dict[str, Any]:
    """When, where and with what the figures were measured (the header of docs/benchmarks.md)."""
    import datetime
    import importlib.metadata
    import os

    cpu = platform.processor()
    if Path("/proc/cpuinfo").exists():
        names = [
            line.split(":", 1)[1].strip()
            for line in Path("/proc/cpuinfo").read_text().splitlines()
            if line.startswith("model name")
        ]
        cpu = names[0] if names else cpu
    versions = {}
    for package in ("eclipse-sumo", "libsumo", "highway-env", "stable-baselines3", "sb3-contrib", "torch", "gymnasium", "numpy"):
        try:
            versions[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            versions[package] = None
    return {
        "date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "machine": f"{os.cpu_count()} x {cpu}, {platform.system()} {platform.machine()}",
        "python": platform.python_version(),
        "versions": versions,
        "scenario": args.scenario,
        "steps": args.steps,
        "repeats": args.repeats,
    }


#: Figures a benchmark produces beside its rows, kept in bench.json but not tabled.
UNTABLED = ("control_period_default_s", "stock_sim_s_per_s")


def table(results: dict[str, float], benches: set[str] | None = None) -> str:
    """The markdown table of ``results``: every row of each benchmark in ``benches`` (the ones that ran; None: each
    benchmark with a figure in ``results``), with whether its target is met. A row of a benchmark that ran without
    its figure is a :class:`BenchError`; figures that no row names (e.g. ``--workers 4``) follow by key."""
    if benches is None:
        benches = {f.bench for f in ROWS if f.key in results}
    missing = [f"{f.key} ({f.bench})" for f in ROWS if f.bench in benches and f.key not in results]
    if missing:
        raise BenchError(f"benchmark figures not measured: {', '.join(missing)}")
    lines = ["| figure | value | unit | target | met |", "|---|---|---|---|---|"]
    for f in ROWS:
        if f.bench in benches:
            lines.append(f"| {f.label} | {_number(results[f.key])} | {f.unit} | {f.target} | {f.met(results[f.key])} |")
    named = {f.key for f in ROWS}
    lines += [f"| `{k}` | {_number(v)} | | | |" for k, v in results.items() if k not in named and k not in UNTABLED]
    return "\n".join(lines)


def _number(value: float) -> str:
    return f"{value:.2f}" if abs(value) < 100 else f"{value:.0f}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.bench", description="Benchmark the SUMO backend and the env.")
    parser.add_argument("--scenario", default="roundabout", help="scenario to measure on (default roundabout)")
    parser.add_argument("--steps", type=int, default=2000, help="steps per timed run")
    parser.add_argument("--repeats", type=int, default=5, help="repeats of each measurement; the median is kept (default 5)")
    parser.add_argument("--resets", type=int, default=50, help="resets per reset measurement (default 50)")
    parser.add_argument("--highway-steps", type=int, default=200, help="env steps per timed highway run")
    parser.add_argument("--no-highway", action="store_true", help="skip the highway-env figures")
    parser.add_argument("--render-steps", type=int, default=600, help="env steps per timed rendering run")
    parser.add_argument("--workers", type=int, nargs="*", default=[1, 2], help="vector-env worker counts (none: skip)")
    parser.add_argument("--vec-steps", type=int, default=1000, help="vector steps per timed run")
    parser.add_argument("--collect-steps", type=int, default=4096, help="env steps per timed PPO rollout (0: skip)")
    parser.add_argument("--ppo-steps", type=int, default=4096, help="PPO training steps per backend (0: skip)")
    parser.add_argument("--light-demand", type=float, default=0.5, help="demand_scale of the equal-traffic comparison")
    parser.add_argument("--eval-episodes", type=int, default=20, help="test episodes timed for the evaluation figure (0: skip)")
    parser.add_argument("--egos", type=int, default=8, help="slots of the many-vehicle figures (0: skip; default 8)")
    parser.add_argument("--json", type=Path, help="also write the figures here")
    args = parser.parse_args(argv)
    results: dict[str, Any] = bench_sumo(args.scenario, args.steps, args.repeats, args.resets)
    benches = {"sumo", "traci", "render"}
    results.update(bench_traci(args.scenario, args.render_steps, args.repeats))
    results.update(bench_render(args.scenario, args.render_steps, args.repeats))
    if args.workers:
        results.update(bench_ceiling(args.scenario, args.vec_steps, args.repeats))
        results.update(bench_vec(args.scenario, args.workers, args.vec_steps, args.repeats))
        benches.add("ceiling")
        if {1, 2} <= set(args.workers):  # the rows' worker counts; others are listed by key
            results["hybrid_2_to_vec_1_ratio"] = results["hybrid_2_workers_steps_per_s"] / results["vec_1_workers_steps_per_s"]
            benches.add("vec")
    if args.collect_steps:
        results.update(bench_collect(args.scenario, args.collect_steps, args.repeats))
        benches.add("collect")
    if args.ppo_steps:
        results.update(bench_ppo(args.scenario, args.ppo_steps, min(args.repeats, 3)))
        benches.add("ppo")
    if args.egos:
        results.update(bench_slots(args.scenario, max(args.steps, args.ppo_steps), min(args.repeats, 3), args.egos))
        benches.add("slots")
    if not args.no_highway:
        benches.add("highway")
        results.update(bench_highway(args.scenario, args.highway_steps, args.repeats))
        # the same comparison with our inflow thinned to the stock env's vehicle count
        light = bench_highway(args.scenario, args.highway_steps, args.repeats, demand_scale=args.light_demand)
        results.update({f"{k}_light": v for k, v in light.items() if not k.startswith("stock")})
        sumo_sim_s = results["env_sim_steps_per_s_default"] * 0.1  # step_length 0.1 s
        results["sumo_to_stock_sim_time_ratio"] = sumo_sim_s / results["stock_sim_s_per_s"]
    if args.eval_episodes:
        results.update(bench_evaluate(args.scenario, args.eval_episodes))
        benches.add("evaluate")
    meta = {**metadata(args), "benches": sorted(benches)}
    print(f"scenario {args.scenario}, {args.steps} steps x {args.repeats} repeats, {meta['machine']}, {meta['date']}")
    try:
        print(table(results, benches))
    except BenchError as exc:
        print(f"bench: error: {exc}", file=sys.stderr)
        return 1
    if args.json:
        args.json.write_text(json.dumps({"meta": meta, "results": results}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
