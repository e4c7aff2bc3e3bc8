"""Simulator backends. Each subpackage imports its simulator lazily, only when chosen."""

from __future__ import annotations

import os
import sys
from typing import TYPE_CHECKING

from sumo_env.config import replace
from sumo_env.errors import ConfigError

if TYPE_CHECKING:
    from sumo_env.backends.base import Backend
    from sumo_env.config import EnvConfig
    from sumo_env.scenarios import Scenario

BACKENDS = ("sumo", "highway")


def make_backend(config: EnvConfig, scenario: Scenario) -> Backend:
    """Build the backend named by ``config.backend`` for ``scenario``."""
    if config.backend == "sumo":
        from sumo_env.backends.sumo import SumoBackend

        return SumoBackend(config, scenario)
    if config.backend == "highway":
        try:
            from sumo_env.backends.highway import HighwayBackend
        except ImportError as exc:  # highway-env is an optional extra
            raise ConfigError(f"backend 'highway' needs highway-env: pip install -e '.[highway]' in a checkout ({exc})") from exc
        return HighwayBackend(config, scenario)
    raise ConfigError(f"unknown backend {config.backend!r}; known: {', '.join(BACKENDS)}")


def has_display() -> bool:
    """Whether a window can open: always on macOS and Windows, elsewhere when an X or Wayland display is set."""
    return not sys.platform.startswith("linux") or bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def configure_rendering(config: EnvConfig, render_mode: str | None) -> EnvConfig:
    """The config a backend needs for ``render_mode``: human mode on SUMO is sumo-gui, which runs through traci.

    A window without a display is refused here, in one line, before a simulator is started."""
    if (render_mode == "human" or config.sumo_gui) and not has_display():
        what = "render_mode='human'" if render_mode == "human" else "sumo_gui=True"
        raise ConfigError(
            f"{what} opens a window but no display is set (DISPLAY is empty): use render_mode='rgb_array' for "
            "images, or run under a virtual display (xvfb-run)"
        )
    if render_mode == "human" and config.backend == "sumo":
        return replace(config, sumo_interface="traci", sumo_gui=True)
    return config
