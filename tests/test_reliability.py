"""Faults: dead, frozen and killed workers end cleanly with one line; bad input everywhere is one line, rc 2."""

import os
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from helpers import ROOT, pendulum

from agents import workers
from agents.vecenv import HybridVecEnv, TimedSubprocVecEnv, WorkerError


@pytest.mark.parametrize("cls", [HybridVecEnv, TimedSubprocVecEnv])
def test_a_frozen_worker_is_reported_and_close_returns(monkeypatch, cls):
    monkeypatch.setattr(workers, "WORKER_TIMEOUT", 2.0)
    venv = cls([pendulum, pendulum], **({"pin": False} if cls is HybridVecEnv else {}))
    try:
        venv.reset()
        worker = venv.processes[-1]
        os.kill(worker.pid, signal.SIGSTOP)
        started = time.monotonic()
        with pytest.raises(WorkerError, match=rf"worker {worker.pid} did not answer within 2 s"):
            venv.step(np.zeros((2, 1), dtype=np.float32))
        assert time.monotonic() - started < 6.0
    finally:
        started = time.monotonic()
        venv.close()
        assert time.monotonic() - started < 10.0
    assert not worker.is_alive()


def test_a_message_is_read_whole_and_a_half_sent_one_gives_up_at_the_deadline():
    """recv_within reads what Connection.send writes, however long; a frame that stops coming ends at check()."""
    import multiprocessing as mp
    import threading

    reader, writer = mp.Pipe(duplex=False)
    try:
        for message in (("ok", 1), ("ok", b"x" * 3_000_000, np.arange(10.0))):  # the second is > the pipe's buffer
            sender = threading.Thread(target=writer.send, args=(message,))
            sender.start()
            got = workers.recv_within(reader, lambda: None)
            sender.join()
            assert got[0] == "ok" and repr(got) == repr(message)
        cut = []
        deadline = time.monotonic() + 1.0

        def deadline_check():
            if time.monotonic() > deadline:
                raise WorkerError("did not answer")

        os.write(writer.fileno(), (1000).to_bytes(4, "big") + b"y" * 10)  # a sender frozen 10 bytes into 1,000
        started = time.monotonic()
        with pytest.raises(WorkerError, match="did not answer"):
            workers.recv_within(reader, deadline_check, on_cut=lambda: cut.append(True))
        assert time.monotonic() - started < 3.0 and cut == [True]  # the pipe is out of step: the caller is told
        writer.close()
        with pytest.raises(EOFError):
            workers.recv_within(reader, lambda: None)
    finally:
        reader.close()


def big_pendulum() -> "object":
    env = pendulum()
    env.unwrapped.big = b"z" * 8_000_000
    return env


def test_a_worker_frozen_half_way_through_a_reply_is_reported_not_waited_for(monkeypatch):
    """The hang once seen on Ctrl-C with frozen workers: conn.poll() saw the first bytes of a reply whose sender
    then stopped, and conn.recv() waited for the rest for ever."""
    venv = HybridVecEnv([pendulum, big_pendulum], pin=False)
    try:
        venv.reset()
        remote = venv.remotes[0]
        remote.send(("get_attr", "big"))  # 8 MB: the worker blocks on the full pipe after its first 64 KiB
        time.sleep(1.0)
        os.kill(remote.process.pid, signal.SIGSTOP)
        started = time.monotonic()
        with pytest.raises(WorkerError, match="did not answer"):
            remote.receive(timeout=2.0)
        assert time.monotonic() - started < 6.0 and remote.broken
    finally:
        started = time.monotonic()
        venv.close()
        assert time.monotonic() - started < 10.0


@pytest.mark.parametrize("cls", [HybridVecEnv, TimedSubprocVecEnv])
def test_a_killed_worker_is_one_error_naming_it(cls):
    venv = cls([pendulum, pendulum], **({"pin": False} if cls is HybridVecEnv else {}))
    try:
        venv.reset()
        worker = venv.processes[-1]
        os.kill(worker.pid, signal.SIGKILL)
        worker.join(5)
        with pytest.raises(WorkerError, match=rf"worker {worker.pid} died \(exit code -9\)"):
            for _ in range(3):  # the first send may still reach the pipe's buffer
                venv.step(np.zeros((2, 1), dtype=np.float32))
    finally:
        venv.close()


@pytest.mark.parametrize("vec_env", ["hybrid", "subproc"])
def test_train_ends_with_one_line_and_the_model_saved_when_a_worker_is_killed(tmp_path, vec_env):
    out = tmp_path / "run"
    cmd = [
        sys.executable,
        "-m",
        "agents.train",
        "--scenario",
        "tiny",
        "--total-timesteps",
        "1000000",
        "--out",
        str(out),
        "--no-progress",
        "--checkpoint-freq",
        "256",
        "--n-envs",
        "2",
        "--vec-env",
        vec_env,
    ]
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    deadline = time.time() + 120
    while time.time() < deadline and not list(out.glob("checkpoints/*.zip")):
        time.sleep(0.5)
    workers = _descendants(proc.pid)  # the worker, and with --vec-env hybrid the forkserver it was forked from
    assert workers, "no worker process found"
    for pid in workers:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    stdout, stderr = proc.communicate(timeout=60)
    err = stderr.decode().strip()
    assert proc.returncode == 1, (stdout.decode()[-500:], err[-2000:])
    assert "Traceback" not in err and err.count("\n") == 0 and "died (exit code" in err and "model is saved" in err
    assert (out / "model.zip").is_file()
    from agents import train
    from agents.atomic import saved_steps

    # --resume continues from the model saved at the death, not from the older checkpoint (steps were lost)
    saved = saved_steps(out / "model.zip")
    assert train.latest_model(out) == out / "model.zip" and saved >= max(train._steps_of(p) for p in out.glob("checkpoints/*"))


def _children(pid: int) -> list[int]:
    return [int(c) for c in subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout.split()]


def _descendants(pid: int) -> list[int]:
    return [p for c in _children(pid) for p in (c, *_descendants(c))]


def test_ctrl_c_ends_train_within_seconds_even_with_a_frozen_worker(tmp_path):
    out = tmp_path / "run"
    cmd = [
        sys.executable,
        "-m",
        "agents.train",
        "--scenario",
        "tiny",
        "--total-timesteps",
        "1000000",
        "--out",
        str(out),
        "--no-progress",
        "--checkpoint-freq",
        "256",
        "--n-envs",
        "2",
    ]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.time() + 120
    while time.time() < deadline and not list(out.glob("checkpoints/*.zip")):
        time.sleep(0.5)
    workers = [g for c in _children(proc.pid) for g in _children(c)]  # forked by the forkserver, a child of train
    assert workers
    for pid in workers:
        os.kill(pid, signal.SIGSTOP)
    started = time.monotonic()
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert time.monotonic() - started < 20.0
    assert proc.returncode == 130 and "Traceback" not in stderr.decode()
    assert (out / "model.zip").is_file()


def test_temporary_folders_of_killed_processes_are_removed(tmp_path, monkeypatch):
    import tempfile

    import gymnasium as gym

    import sumo_env

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = tmp_path / f"sumo_env_{dead.pid}_abc"
    alive = tmp_path / f"sumo_env_{os.getppid()}_def"
    stale.mkdir()
    alive.mkdir()
    env = gym.make(sumo_env.ENV_ID, scenario="tiny")
    env.close()
    assert not stale.exists() and alive.exists()


@pytest.mark.parametrize(
    "options, match",
    [
        ({"demand_scale": float("inf")}, "demand_scale must be a finite number"),
        ({"demand_scale": 1e5}, r"demand_scale must be in \[0, 10\]"),
        ({"max_episode_time": -5.0}, r"max_episode_time must be in \(0, 3600\]"),
        ({"max_episode_time": 0.0}, r"max_episode_time must be in \(0, 3600\]"),
        ({"sumo_safety": "no"}, "sumo_safety must be true or false, got 'no'"),
        ({"neighbours": True}, "neighbours must be an integer, got True"),
        ({"control_period": "0.5"}, "control_period must be a number, got '0.5'"),
        ({"reward": 5}, "reward must be a mapping"),
        ({"reward": {"safe": "x"}}, "reward.safe must be a number, got 'x'"),
    ],
)
def test_bad_env_options_are_one_line_errors(options, match):
    import gymnasium as gym

    import sumo_env
    from sumo_env.errors import ConfigError

    with pytest.raises(ConfigError, match=match) as err:
        gym.make(sumo_env.ENV_ID, scenario="tiny", **options)
    assert "\n" not in str(err.value)


def test_bad_backends_reset_options_and_early_steps_are_the_projects_one_line_errors(monkeypatch):
    import gymnasium as gym

    import sumo_env
    from sumo_env.errors import ConfigError, UsageError

    with pytest.raises(ConfigError, match="backend must be 'sumo' or 'highway'"):
        gym.make(sumo_env.ENV_ID, backend=None)
    env = gym.make(sumo_env.ENV_ID, scenario="tiny")
    try:
        with pytest.raises(UsageError, match="before reset"):  # the project's error, not Gymnasium's ResetNeeded
            env.step(np.zeros(2, dtype=np.float32))
        entry, exit_ = env.unwrapped.backend.ego_pairs[0]
        for route, match in [
            ((entry, entry), "must differ"),
            ("abc", "two edge ids"),
            ((entry,), "two edge ids"),
            ((entry, 3), "two edge ids"),
            ((entry, exit_, exit_), "two edge ids"),
        ]:
            with pytest.raises(ConfigError, match=match) as err:
                env.reset(seed=0, options={"route": route})
            assert "\n" not in str(err.value)
        _obs, info = env.reset(seed=0, options={"route": [entry, exit_]})  # a list is a route too
        assert (info["entry"], info["exit"]) == (entry, exit_)
    finally:
        env.close()


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_a_window_without_a_display_is_one_line_before_any_simulator_starts(monkeypatch, backend):
    import gymnasium as gym

    import sumo_env
    from sumo_env.errors import ConfigError

    monkeypatch.setattr(sys, "platform", "linux")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(ConfigError, match="no display is set"):
        gym.make(sumo_env.ENV_ID, backend=backend, scenario="roundabout", render_mode="human")
    if backend == "sumo":
        with pytest.raises(ConfigError, match="sumo_gui=True opens a window"):
            gym.make(sumo_env.ENV_ID, scenario="tiny", sumo_interface="traci", sumo_gui=True)


def test_complex_and_non_finite_actions_are_refused(fake_env):
    from sumo_env.errors import ActionError

    env = fake_env()
    env.reset(seed=0)
    for action in (np.array([0.5 + 1j, 0.0]), [float("nan"), 0.0], [[1.0, 2.0, 3.0]]):
        with pytest.raises(ActionError):
            env.step(action)


def test_using_a_closed_env_is_a_usage_error():
    import gymnasium as gym

    import sumo_env
    from sumo_env.errors import UsageError

    env = gym.make(sumo_env.ENV_ID, scenario="tiny")
    env.reset(seed=0)
    env.close()
    for call in (lambda: env.reset(seed=0), lambda: env.step(np.zeros(2, dtype=np.float32))):
        with pytest.raises(UsageError, match="closed"):
            call()


@pytest.mark.parametrize(
    "content, match",
    [
        ("weights: {collision: -1, lane_centering: 1, efficiency: 1, comfort: 1, energy: 1}", "must be a finite number >= 0"),
        ("weights: {collision: .nan, lane_centering: 1, efficiency: 1, comfort: 1, energy: 1}", "must be a finite number >= 0"),
        ("weights: {collision: 0, lane_centering: 0, efficiency: 0, comfort: 0, energy: 0}", "sum to 0"),
    ],
)
def test_bad_weights_are_refused(tmp_path, capsys, content, match):
    from agents import evaluate

    path = tmp_path / "w.yml"
    path.write_text(content + "\n")
    assert (
        evaluate.main(
            [
                "--controller",
                "lane-follower",
                "--scenario",
                "tiny",
                "--weights",
                str(path),
                "--episodes",
                "1",
                "--out",
                str(tmp_path / "o"),
            ]
        )
        == 2
    )
    err = capsys.readouterr().err.strip()
    assert match in err and "\n" not in err and not (tmp_path / "o").exists()


@pytest.mark.parametrize("content", [b"", b"PK\x03\x04 not a zip at all", os.urandom(2000)])
def test_a_corrupt_model_is_one_line_for_evaluate(tmp_path, capsys, content):
    from agents import evaluate

    path = tmp_path / "model.zip"
    path.write_bytes(content)
    assert evaluate.main([str(path), "--algo", "ppo", "--scenario", "tiny", "--episodes", "1", "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert "not a readable PPO model" in err and "\n" not in err


def test_a_corrupt_run_config_is_one_line(tmp_path, capsys):
    from agents import evaluate, train

    (tmp_path / "model.zip").write_bytes(b"x")
    (tmp_path / "config.yaml").write_text("algo: ppo\nbackend: [1\n")
    assert train.main(["--resume", str(tmp_path), "--total-timesteps", "10"]) == 2
    assert evaluate.main([str(tmp_path), "--episodes", "1"]) == 2
    errs = capsys.readouterr().err.strip().splitlines()
    assert len(errs) == 2 and all("config.yaml" in e and "not valid YAML" in e for e in errs)


@pytest.mark.parametrize(
    "how, match",
    [
        ("os.kill(os.getpid(), signal.SIGSEGV)", "SUMO crashes on it during the warm-up (signal 11)"),
        ("sys.stderr.write('Error: lane index out of range\\n'); sys.exit(1)", "SUMO refused it: Error: lane index out of range"),
    ],
)
def test_a_network_sumo_crashes_on_fails_in_a_child_process_not_in_ours(tmp_path, monkeypatch, how, match):
    """The warm-up runs first in a child SUMO: a segfault there is a one-line error naming the file."""
    import gymnasium as gym

    import sumo_env
    from sumo_env.backends.sumo import backend as sumo_backend
    from sumo_env.errors import ScenarioError

    fake = tmp_path / "sumo"
    fake.write_text(f"#!{sys.executable}\nimport os, signal, sys\n{how}\n")
    fake.chmod(0o755)
    monkeypatch.setattr(sumo_backend, "sumo_binary", lambda: str(fake))
    env = gym.make(sumo_env.ENV_ID, backend="sumo", scenario="tiny")
    try:
        with pytest.raises(ScenarioError, match=re.escape(match)) as caught:
            env.reset(seed=0)
        assert "tiny.net.xml" in str(caught.value) and "\n" not in str(caught.value)
    finally:
        env.close()


def test_an_unseeded_reset_draws_another_start_when_the_entry_is_blocked_and_a_seeded_one_says_so(fake_env):
    from fakes import FakeBackend

    from sumo_env.env import UNSEEDED_ENTRY_ATTEMPTS
    from sumo_env.errors import EntryBlocked

    class Jammed(FakeBackend):
        def __init__(self, jams):
            super().__init__()
            self.jams = jams

        def reset(self, seed, rng, route=None):
            if self.jams > 0:
                self.jams -= 1
                raise EntryBlocked("the ego could not enter 'in0' within 30 s (entry blocked by traffic)")
            return super().reset(seed, rng, route)

    env = fake_env(Jammed(jams=2))
    env.reset()  # training: two blocked starts, then one that enters
    assert env.unwrapped.backend.jams == 0
    env = fake_env(Jammed(jams=1))
    with pytest.raises(EntryBlocked):
        env.reset(seed=5)  # a seeded episode is what it is
    env = fake_env(Jammed(jams=UNSEEDED_ENTRY_ATTEMPTS))
    with pytest.raises(EntryBlocked):  # a road that never lets the ego in still ends, in one line
        env.reset()


def test_blocked_entries_at_a_high_demand_are_counted_and_the_finished_episodes_kept(tmp_path, capsys):
    """At 5x demand the roundabout's entries block most seeded starts: they are counted as blocked, the episodes that
    did start are scored and written (the whole evaluation used to abort, losing every finished episode)."""
    import json

    from agents import evaluate

    out = tmp_path / "jam"
    assert (
        evaluate.main(["--controller", "map-limit", "--episodes", "6", "--demand", "5", "--out", str(out), "--no-progress"]) == 0
    )
    result = json.loads((out / "demand-5" / "eval.json").read_text())
    assert result["blocked_entries"] >= 1 and result["episodes"] >= 1
    assert result["episodes"] + result["blocked_entries"] == 6
    assert all(s not in result["blocked_seeds"] for s in (e["seed"] for e in result["episode_records"]))
    assert "had their entry blocked by traffic" in (out / "demand-5" / "eval.md").read_text()


def test_an_interrupt_during_a_write_is_held_until_the_file_is_complete(tmp_path):
    """Ctrl-C inside a model save (torch's zip writer) turned into a RuntimeError from the half-closed archive and a
    traceback; train's handler now asks agents.atomic to hold it: the write completes, then KeyboardInterrupt."""
    from agents import atomic

    assert atomic.defer_interrupt() is False  # no write under way: the handler raises at once

    def write(tmp):
        with open(tmp, "w") as f:
            f.write("first half ")
            assert atomic.defer_interrupt() is True  # what the signal handler does mid-write
            f.write("second half")

    target = tmp_path / "model.zip"
    with pytest.raises(KeyboardInterrupt):
        atomic.write_with(target, write)
    assert target.read_text() == "first half second half"
    assert atomic.defer_interrupt() is False  # nothing left held
    atomic.write_text(tmp_path / "next.txt", "ok")  # and the next write is not interrupted
