"""Simulator backends. Each subpackage imports its simulator lazily, only when chosen."""

from __future__ import annotations

import importlib
import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from sumo_env.config import replace
from sumo_env.errors import ConfigError

if TYPE_CHECKING:
    from sumo_env.backends.base import Backend
    from sumo_env.config import EnvConfig
    from sumo_env.scenarios import Scenario


@dataclass(frozen=True)
class BackendSpec:
    """One simulator backend: where its class lives and what the rest of the toolkit needs to know about it.

    Adding a backend is one :func:`register` call and its own subpackage (a class with the
    :class:`~sumo_env.backends.base.Backend` interface, built as ``cls(config, scenario)``); its own env options
    are :class:`~sumo_env.config.EnvConfig` fields named in ``options``, refused on every other backend.
    """

    name: str
    """The ``backend=`` name."""
    title: str
    """The simulator's name in messages and tables."""
    module: str
    """The subpackage that imports the simulator (imported only when the backend is chosen)."""
    class_name: str
    """The backend class in ``module``."""
    lane_width: float
    """The lane width (m) of its roads: the scripted drivers turn the observation's ``lane_distance`` (in lane widths;
    the observation has no lane width) back into metres with it. SUMO's networks here are built with 3.5 m lanes,
    highway-env's are 4 m."""
    options: Mapping[str, Any] = field(default_factory=dict)
    """EnvConfig options only this backend understands, with their defaults (the value every other backend needs)."""
    option_values: Mapping[str, tuple[Any, ...]] = field(default_factory=dict)
    """Values of a shared EnvConfig option that only this backend understands (refused on every other backend)."""
    extra: str | None = None
    """The pip extra that installs its simulator, for the error when it is missing (None: a core dependency)."""
    slots: bool = False
    """Whether one simulation can hold several controlled vehicles (``train --egos``)."""

    def load(self) -> type:
        """The backend class (its simulator imported now)."""
        try:
            module = importlib.import_module(self.module)
        except ImportError as exc:
            if self.extra is None:
                raise
            raise ConfigError(
                f"backend {self.name!r} needs {self.title}: pip install -e '.[{self.extra}]' in a checkout ({exc})"
            ) from exc
        return getattr(module, self.class_name)


#: The backends by name (:func:`register`).
REGISTRY: dict[str, BackendSpec] = {}


def register(spec: BackendSpec) -> BackendSpec:
    """Add a backend to :data:`REGISTRY` (a name means one entry: a second registration of a name is refused)."""
    if spec.name in REGISTRY:
        raise ConfigError(f"backend {spec.name!r} is registered already")
    REGISTRY[spec.name] = spec
    return spec


def names() -> tuple[str, ...]:
    """The registered backends' names, in registration order."""
    return tuple(REGISTRY)


def get(name: str) -> BackendSpec:
    """The backend named ``name``, or a one-line error naming the known ones."""
    if name not in REGISTRY:
        raise ConfigError(f"unknown backend {name!r}; known: {', '.join(REGISTRY)}")
    return REGISTRY[name]


register(
    BackendSpec(
        "sumo",
        "SUMO",
        "sumo_env.backends.sumo",
        "SumoBackend",
        lane_width=3.5,
        options={"sumo_interface": "auto", "sumo_gui": False, "autopilot": False},
        slots=True,
    )
)
register(
    BackendSpec(
        "highway",
        "highway-env",
        "sumo_env.backends.highway",
        "HighwayBackend",
        lane_width=4.0,
        option_values={"steering_mode": ("angle",)},
        extra="highway",
    )
)
#: The built-in backends' names (CLI choices).
BACKENDS = names()


def make_backend(config: EnvConfig, scenario: Scenario) -> Backend:
    """Build the backend named by ``config.backend`` for ``scenario``."""
    return get(config.backend).load()(config, scenario)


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
