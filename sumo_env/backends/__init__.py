"""Simulator backends. Each submodule imports its simulator lazily, only when chosen."""

from __future__ import annotations

from typing import TYPE_CHECKING

from sumo_env.errors import ConfigError

if TYPE_CHECKING:
    from sumo_env.backends.base import Backend
    from sumo_env.config import EnvConfig
    from sumo_env.scenarios import Scenario

BACKENDS = ("sumo", "highway")


def make_backend(config: EnvConfig, scenario: Scenario) -> Backend:
    """Build the backend named by ``config.backend``."""
    if config.backend == "sumo":
        from sumo_env.backends.sumo import SumoBackend

        return SumoBackend(config, scenario)
    if config.backend == "highway":
        raise ConfigError("backend 'highway' is not available yet (issue #3); use backend='sumo'")
    raise ConfigError(f"unknown backend {config.backend!r}; known: {', '.join(BACKENDS)}")
