"""Plots of evaluation episodes: the ego's trajectory over the network coloured by speed, and
per-episode time series of speed, acceleration, lane offset, TTC and the reward terms."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

#: Reward terms drawn in the time series.
SERIES_TERMS = ("lane_centering", "ttc", "efficient", "comfort", "energy", "total")
TTC_CAP = 10.0


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_trajectory(trace: dict[str, list[float]], road: Any, out: Path, title: str = "") -> Path:
    """The ego's path over the road geometry (:class:`sumo_env.render.RoadGeometry`), coloured by speed."""
    plt = _pyplot()
    from matplotlib.collections import LineCollection

    x, y, speed = (np.asarray(trace[k]) for k in ("x", "y", "speed"))
    fig, ax = plt.subplots(figsize=(6.5, 6))
    margin = 40.0
    lo, hi = np.array([x.min(), y.min()]) - margin, np.array([x.max(), y.max()]) + margin
    for area in road.areas:
        ax.fill(area[:, 0], area[:, 1], color="0.75", lw=0)
    for line, width in road.lanes:
        inside = (line[:, 0] > lo[0] - 100) & (line[:, 0] < hi[0] + 100) & (line[:, 1] > lo[1] - 100) & (line[:, 1] < hi[1] + 100)
        if inside.any():
            ax.plot(line[:, 0], line[:, 1], color="0.75", lw=width * 2.0, solid_capstyle="butt", zorder=1)
    points = np.column_stack([x, y]).reshape(-1, 1, 2)
    segments = np.concatenate([points[:-1], points[1:]], axis=1)
    lines = LineCollection(segments, cmap="viridis", linewidths=3, zorder=3)
    lines.set_array(speed[1:])
    ax.add_collection(lines)
    fig.colorbar(lines, ax=ax, label="speed (m/s)", shrink=0.8)
    ax.plot(x[0], y[0], "o", color="tab:green", zorder=4, label="start")
    ax.plot(x[-1], y[-1], "X", color="tab:red", zorder=4, label="end")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper right")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def plot_series(trace: dict[str, Any], out: Path, title: str = "") -> Path:
    """Speed (with the limit), acceleration, lane offset, TTC and reward terms against time."""
    plt = _pyplot()
    t = np.asarray(trace["time"])
    fig, axes = plt.subplots(5, 1, figsize=(8, 10), sharex=True)
    axes[0].plot(t, trace["speed"], label="speed")
    axes[0].plot(t, trace["speed_limit"], "--", color="0.5", label="limit")
    axes[0].set_ylabel("m/s")
    axes[0].legend(loc="lower right")
    axes[1].plot(t, trace["acceleration"], color="tab:orange")
    axes[1].set_ylabel("accel. (m/s²)")
    axes[2].plot(t, trace["lane_offset"], color="tab:purple")
    axes[2].axhline(0, color="0.6", lw=0.8)
    axes[2].set_ylabel("lane offset (m)")
    ttc = np.minimum(np.asarray(trace["ttc"], dtype=float), TTC_CAP)
    axes[3].plot(t, ttc, color="tab:red")
    axes[3].set_ylabel(f"TTC (s, cap {TTC_CAP:g})")
    for term in SERIES_TERMS:
        axes[4].plot(t, trace["rewards"][term], label=term, lw=1.2 if term != "total" else 2.0)
    axes[4].set_ylabel("reward terms")
    axes[4].legend(loc="lower left", ncol=3, fontsize=8)
    axes[4].set_xlabel("time (s)")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].set_title(title)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


def write_gif(frames: list[np.ndarray], out: Path, fps: float) -> Path:
    """Frames (H, W, 3 uint8) as an animated GIF."""
    from PIL import Image

    images = [Image.fromarray(f) for f in frames]
    images[0].save(out, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0, optimize=False)
    return out
