"""The benchmark script runs end to end (tiny sizes; its figures are not checked: timings are not tests)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_bench_runs_and_writes_every_figure(tmp_path):
    out = tmp_path / "bench.json"
    cmd = [
        sys.executable,
        "-m",
        "tools.bench",
        "--steps",
        "50",
        "--repeats",
        "1",
        "--resets",
        "2",
        "--highway-steps",
        "10",
        "--render-steps",
        "10",
        "--workers",
        "1",
        "2",
        "--vec-steps",
        "20",
        "--collect-steps",
        "128",
        "--ppo-steps",
        "256",
        "--eval-episodes",
        "1",
        "--egos",
        "4",
        "--json",
        str(out),
    ]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    data = json.loads(out.read_text())
    figures = data["results"]
    assert data["meta"]["versions"]["eclipse-sumo"] == "1.28.0" and data["meta"]["date"]
    for key in (
        "env_to_raw_ratio_default",
        "reset_ms_median",
        "ceiling_2_to_1_ratio",
        "vec_2_to_1_ratio",
        "hybrid_2_to_1_ratio",
        "collect_2_parallel_to_1_ratio",
        "collect_2_parallel_to_independent_ratio",
        "ppo_sumo_2_to_1_ratio",
        "ppo_sumo_to_env_ratio",
        "ppo_sumo_batch256_to_env_ratio",
        "ppo_sumo_to_stock_ratio",
        "ppo_highway_steps_per_s",
        "highway_to_stock_ratio",
        "eval_100_episodes_s",
        "slots_many_to_one_ratio",
        "slots_ppo_many_to_one_ratio",
        "slots_tiled_to_one_ratio",
        "slots_ppo_tiled_to_one_ratio",
        "libsumo_to_traci_ratio",
    ):
        assert figures[key] > 0, key
    from tools.bench import ROWS

    assert not [key for _label, key, *_rest in ROWS if key not in figures]  # a row whose figure nothing produced
    assert "| PPO rollout collection" in proc.stdout
    report = tmp_path / "benchmarks.md"
    assert subprocess.run([sys.executable, "-m", "tools.bench_report", str(out), "--out", str(report)], cwd=ROOT).returncode == 0
    text = report.read_text()
    assert text.startswith("# Benchmarks") and "eclipse-sumo 1.28.0" in text and "| evaluation: 100 test episodes" in text
