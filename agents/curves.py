"""Training curves: read monitor files, find where the reward stabilises, plot (the paper's Figure 3)."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import numpy as np


def monitor_files(run_dir: Path) -> list[Path]:
    """Monitor CSVs of a run in training order (earlier parts first, after a --resume)."""
    parts = sorted(run_dir.glob("part*.monitor.csv"), key=lambda p: int(p.name[4:].split(".")[0]))
    current = run_dir / "monitor.csv"
    return parts + ([current] if current.exists() else [])


def read_episodes(run_dir: Path) -> dict[str, np.ndarray]:
    """Episode rewards, lengths and success flags, in order, from every monitor file of a run."""
    rewards, lengths, success = [], [], []
    for path in monitor_files(run_dir):
        with path.open() as f:
            lines = [line for line in f if not line.startswith("#")]
        for row in csv.DictReader(lines):
            rewards.append(float(row["r"]))
            lengths.append(int(float(row["l"])))
            success.append(row.get("is_success", "False") in ("True", "1", "1.0"))
    return {"reward": np.array(rewards), "length": np.array(lengths), "success": np.array(success, dtype=bool)}


def rolling_mean(values: np.ndarray, window: int) -> np.ndarray:
    if len(values) == 0:
        return values
    window = max(1, min(window, len(values)))
    kernel = np.ones(window) / window
    head = np.cumsum(values[: window - 1]) / np.arange(1, window)
    return np.concatenate([head, np.convolve(values, kernel, mode="valid")])


def stabilisation_episode(rewards: np.ndarray, window: int | None = None, tolerance: float = 0.1) -> int | None:
    """First episode from which the rolling mean stays within ``tolerance`` of its final level.

    The final level is the mean of the last ``window`` episodes; the band is
    ``tolerance * max(|final|, spread)`` where spread is the rolling mean's range, so a curve
    that ends near zero still gets a band. None with fewer than 2 windows of episodes, or when
    the reward has not stayed in the band for at least one window.
    """
    n = len(rewards)
    window = window or max(10, n // 20)
    if n < 2 * window:
        return None
    smooth = rolling_mean(rewards, window)
    final = float(np.mean(rewards[-window:]))
    band = tolerance * max(abs(final), float(smooth.max() - smooth.min()), 1e-9)
    outside = np.nonzero(np.abs(smooth - final) > band)[0]
    first = 0 if len(outside) == 0 else int(outside[-1]) + 1
    return first if first <= n - window else None  # stable for at least one window, or not (yet) stable


def plot_training_curve(run_dir: Path, out: Path | None = None, title: str = "") -> dict[str, Any]:
    """Plot episode reward against episodes (raw and rolling mean) and mark the stabilisation episode."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    episodes = read_episodes(run_dir)
    rewards = episodes["reward"]
    n = len(rewards)
    window = max(10, n // 20)
    stable = stabilisation_episode(rewards, window)
    fig, ax = plt.subplots(figsize=(7, 4))
    if n:
        ax.plot(np.arange(1, n + 1), rewards, color="tab:blue", alpha=0.25, lw=0.8, label="episode reward")
        ax.plot(np.arange(1, n + 1), rolling_mean(rewards, window), color="tab:blue", lw=2, label=f"rolling mean ({window})")
    if stable is not None:
        ax.axvline(stable + 1, color="tab:red", ls="--", lw=1, label=f"stable from episode {stable + 1}")
    ax.set_xlabel("episode")
    ax.set_ylabel("episode reward")
    ax.set_title(title or run_dir.name)
    ax.grid(alpha=0.3)
    if n:
        ax.legend(loc="lower right")
    fig.tight_layout()
    out = out or run_dir / "curve.png"
    fig.savefig(out, dpi=120)
    plt.close(fig)
    summary = {
        "episodes": n,
        "stable_from_episode": None if stable is None else stable + 1,
        "final_mean_reward": float(np.mean(rewards[-window:])) if n else None,
        "final_success_rate": float(np.mean(episodes["success"][-window:])) if n else None,
        "curve": out.name,
    }
    (run_dir / "curve.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary
