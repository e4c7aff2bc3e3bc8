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

    assert not [f.key for f in ROWS if f.key not in figures]  # a row whose figure nothing produced
    assert sorted(data["meta"]["benches"]) == sorted({f.bench for f in ROWS})
    assert "| PPO rollout collection" in proc.stdout
    report = tmp_path / "benchmarks.md"
    assert subprocess.run([sys.executable, "-m", "tools.bench_report", str(out), "--out", str(report)], cwd=ROOT).returncode == 0
    text = report.read_text()
    assert text.startswith("# Benchmarks") and "eclipse-sumo 1.28.0" in text and "| evaluation: 100 test episodes" in text


def test_the_table_is_built_from_the_figures_that_ran_and_a_missing_one_is_an_error():
    from tools.bench import ROWS, BenchError, Figure, table

    render = {f.key: 1.0 for f in ROWS if f.bench == "render"}
    text = table({**render, "vec_4_workers_steps_per_s": 123.0}, {"render"})
    assert text.count("\n") == 2 + len(render)  # header, rule, the render rows and the figure no row names
    assert "| `vec_4_workers_steps_per_s` | 123 |" in text
    assert "| SUMO env step, render_mode rgb_array, render() not called" in text and "| ~1 | yes |" in text
    with pytest.raises(BenchError, match="reset_ms_median \\(sumo\\)"):
        table(render, {"render", "sumo"})
    assert table(render, None).count("\n") == 1 + len(render)  # None: the benchmarks with a figure in the results
    assert [Figure("x", "", "k", "", t).met(v) for t, v in ((">= 2", 2.0), ("< 10", 12.0), ("~1", 0.95), ("", 5.0))] == [
        "yes",
        "no",
        "yes",
        "",
    ]
