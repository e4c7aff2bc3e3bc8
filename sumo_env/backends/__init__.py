"""Simulator backends. Each submodule imports its simulator lazily, only when chosen."""

from __future__ import annotations

from typing import TYPE_CHECKING

from sumo_env.errors import ConfigError

if TYPE_CHECKING:
    from sumo_env.backends.base import Backend
    from sumo_env.config import EnvConfig

BACKENDS = ("sumo", "highway")


def make_backend(config: EnvConfig) -> Backend:
    """Build the backend named by ``config.backend`` for ``config.scenario``."""
    if config.backend == "sumo":
        from sumo_env.backends.sumo import SumoBackend
        from sumo_env.scenarios import load_scenario

        return SumoBackend(config, load_scenario(config.scenario))
    if config.backend == "highway":
        try:
            from sumo_env.backends.highway import HighwayBackend
        except ImportError as exc:  # highway-env is an optional extra
            raise ConfigError(f"backend 'highway' needs highway-env: pip install 'sumo-env[highway]' ({exc})") from exc
        return HighwayBackend(config)
    raise ConfigError(f"unknown backend {config.backend!r}; known: {', '.join(BACKENDS)}")
