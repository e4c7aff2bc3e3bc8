"""Faults: dead, frozen and killed workers end cleanly with one line; bad input everywhere is one line, rc 2."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from helpers import ROOT, pendulum

from agents import vecenv
from agents.vecenv import HybridVecEnv, TimedSubprocVecEnv, WorkerError


@pytest.mark.parametrize("cls", [HybridVecEnv, TimedSubprocVecEnv])
def test_a_frozen_worker_is_reported_and_close_returns(monkeypatch, cls):
    monkeypatch.setattr(vecenv, "WORKER_TIMEOUT", 2.0)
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
    cmd = [sys.executable, "-m", "agents.train", "--scenario", "tiny", "--total-timesteps", "1000000", "--out", str(out),
           "--no-progress", "--checkpoint-freq", "256", "--n-envs", "2", "--vec-env", vec_env]  # fmt: skip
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


def _children(pid: int) -> list[int]:
    return [int(c) for c in subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout.split()]


def _descendants(pid: int) -> list[int]:
    return [p for c in _children(pid) for p in (c, *_descendants(c))]


def test_ctrl_c_ends_train_within_seconds_even_with_a_frozen_worker(tmp_path):
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "agents.train", "--scenario", "tiny", "--total-timesteps", "1000000", "--out", str(out),
           "--no-progress", "--checkpoint-freq", "256", "--n-envs", "2"]  # fmt: skip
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
