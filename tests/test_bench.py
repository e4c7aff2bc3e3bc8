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
    cmd = [sys.executable, "-m", "tools.bench", "--steps", "50", "--repeats", "1", "--resets", "2", "--highway-steps", "10",
           "--render-steps", "10", "--workers", "1", "2", "--vec-steps", "20", "--collect-steps", "128",
           "--ppo-steps", "256", "--json", str(out)]  # fmt: skip
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    figures = json.loads(out.read_text())
    for key in ("env_to_raw_ratio_default", "reset_ms_median", "ceiling_2_to_1_ratio", "vec_2_to_1_ratio",
                "hybrid_2_to_1_ratio", "collect_2_parallel_to_1_ratio", "collect_2_parallel_to_independent_ratio",
                "ppo_sumo_2_to_1_ratio", "ppo_highway_steps_per_s", "highway_to_stock_ratio"):  # fmt: skip
        assert figures[key] > 0, key
    assert "| PPO rollout collection" in proc.stdout
