"""Typed, frozen configuration of the driving environment.

Every option has a docstring; unknown keys are an error (:func:`from_mapping`), never
silently dropped. Variants are made with :func:`dataclasses.replace`.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import sys
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from sumo_env.errors import ConfigError

if TYPE_CHECKING:
    from sumo_env.scenarios import Scenario

T = TypeVar("T")

COORDINATES = ("ego", "relative", "absolute")
OBSERVATIONS = ("table1", "extended", "conflict", "following", "following-gap")
#: Upper bounds of options whose larger values only exhaust memory or never return (a demand of 1e5 never reset).
MAX_DEMAND_SCALE = 10.0
MAX_EPISODE_TIME = 3600.0
SUMO_INTERFACES = ("auto", "libsumo", "traci")
#: Env options that let the simulator drive or protect the ego, with their honest defaults: a result that sets one is
#: privileged (marked in every table), and ``evaluate`` / ``train`` refuse them unless told ``--privileged``.
PRIVILEGED_OPTIONS = {"sumo_safety": False, "autopilot": False}
STEERING_MODES = ("lateral", "offset", "angle")
THROTTLE_MODES = ("acceleration", "target", "target-ahead", "acceleration-capped")


@dataclass(frozen=True)
class RewardConfig:
    """Weights and clips of the paper's integrated reward (equations 1-12)."""

    safe: float = 0.6
    """Weight of R_safe in R_total (eq. 12)."""
    efficient: float = 0.25
    """Weight of R_efficient in R_total (eq. 12)."""
    comfort: float = 0.1
    """Weight of R_comfort in R_total (eq. 12)."""
    energy: float = 0.05
    """Weight of R_energy in R_total (eq. 12)."""
    arrive: float = 1.0
    """Weight of R_arrive in R_total (eq. 12)."""
    collision: float = 0.0
    """Extra reward on the step of a collision (the paper has none: 0). Use a negative value to penalise."""
    right_of_way: float = 0.0
    """Extra reward on a step with a right-of-way violation (:func:`sumo_env.frame.right_of_way_violation`: entering a
    conflict area ahead of a priority vehicle under 2 s away; the paper has none: 0). Negative to penalise: it tells
    a learner a gap was too short on every such entry, not only on the few that end in a collision."""
    off_road: float = 0.0
    """Extra reward on the step the ego leaves the road (the paper has none: 0). An off-road episode ends and scores
    0, as an at-fault collision does, yet without a price here it ends the reward's stream like an arrival short of
    the exit. highway-env's bicycle model can leave the road; SUMO's sublane model keeps the car on its lane, so on
    SUMO it never applies."""
    timeout: float = 0.0
    """Extra reward on the step an episode is cut short of the exit: it runs out of time, or the simulator removes the
    stuck ego (SUMO teleports a car stuck for 30 s) (the paper has none: 0). Negative to price the standstill
    equilibrium: without it a driver that stops short of the entry ends its episode with little lost, which is cheaper
    than the collisions an untrained driver meets on its way, and from scratch a policy can learn to stand still."""
    offset: float = 0.0
    """Constant added to R_total every step (the paper: 0). A negative offset makes idling cost: with the
    paper's all-positive step rewards an agent can score more by standing still than by reaching its exit."""
    progress: float = 0.0
    """Weight of a potential-based shaping term on route progress (the paper: 0): ``progress * (gamma * p' - p)``
    with ``p`` the share of the route driven before the step and ``p'`` after (0 once the episode ends). Shaping of
    this form (Ng, Harada & Russell 1999) leaves the optimal policy unchanged while it rewards moving on."""
    gamma: float = 0.99
    """The discount of the progress shaping; set it to the training algorithm's gamma."""
    ttc_weight: float = 0.7
    """Share of R_TTC in R_safe (eq. 3)."""
    lane_centering_weight: float = 0.3
    """Share of R_LC in R_safe (eq. 3)."""
    ttc_threshold: float = 3.0
    """The 3 s of eq. 2: R_TTC = 1 - ttc_threshold / TTC."""
    ttc_floor: float = -5.0
    """Lower clip of R_TTC (eq. 2 tends to minus infinity as TTC -> 0); -5 is reached at TTC = 0.5 s."""

    def __post_init__(self) -> None:
        check_types(self, "reward")
        if not self.ttc_threshold > 0:
            raise ConfigError(f"reward.ttc_threshold must be > 0, got {self.ttc_threshold}")
        if self.ttc_floor > 0:
            raise ConfigError(f"reward.ttc_floor must be <= 0, got {self.ttc_floor}")
        if not 0 < self.gamma <= 1:
            raise ConfigError(f"reward.gamma must be in (0, 1], got {self.gamma}")


@dataclass(frozen=True)
class EnvConfig:
    """Options of ``sumo_env/Roundabout-v0``, given as ``gym.make`` keyword arguments."""

    backend: str = "sumo"
    """Simulator: "sumo" (libsumo/traci) or "highway" (highway-env)."""
    scenario: str | Scenario = "roundabout"
    """A shipped scenario's name, a scenario folder, a scenario .toml or a .net.xml path, or a resolved
    :class:`~sumo_env.scenarios.Scenario`; resolved once, here (:func:`~sumo_env.scenarios.load_scenario`)."""
    observation: str = "table1"
    """"table1": the paper's Table I features (the default); "extended": Table I plus a row of what Table I lacks
    to drive at the limit and yield: the lane's and the next lane's speed limits, the distance to the lane's end,
    the TTC of the car in the ego's path (from observed cars only) and the route's completed share; "conflict":
    "extended" plus a row on the ego's next give-way point (its distance, the nearest priority vehicle's time to
    it, the ego's own, the margin: :mod:`sumo_env.observation`); "following": "conflict" plus a row with the
    frame's TTC (the backend's leader along the ego's lanes and junction foes, in sensing range) and its
    urgency, which a straight-corridor TTC misses on a ring; "following-gap": "following" with that leader's
    bumper gap and closing speed in the row's free columns (the TTC is blind while the ego stands)."""
    neighbours: int = 8
    """Number of nearest vehicles observed (rows after the ego row)."""
    control_period: float = 0.5
    """Seconds of simulated time per env step (a multiple of step_length)."""
    step_length: float = 0.1
    """Simulator integration step in seconds."""
    sumo_safety: bool = False
    """Let SUMO's own safe-speed and right-of-way checks override the ego (off: a bad policy can crash)."""
    coordinates: str = "ego"
    """Neighbour rows: "ego" (relative, rotated into the ego's heading), "relative" (world axes) or "absolute"."""
    sensing_radius: float = 60.0
    """Vehicles farther than this (m) from the ego are not observed."""
    position_scale: float = 150.0
    """Positions are divided by this (m) and clipped to [-1, 1]."""
    speed_scale: float = 20.0
    """Velocities are divided by this (m/s) and clipped to [-1, 1]."""
    max_speed: float = 20.0
    """The ego's maximum achievable speed v_max (m/s): the env clamps to it; used in eq. 5 and VSP_max."""
    demand_scale: float = 1.0
    """Multiplies the scenario's human demand (veh/h per entry->exit pair), on both backends."""
    max_episode_time: float | None = None
    """Simulated seconds before truncation; None takes the scenario's value."""
    sumo_interface: str = "auto"
    """SUMO backend only: "libsumo" (embedded, fast; one simulation per process), "traci" (a SUMO process reached
    through a socket, 8-9x slower a step; also serves sumo-gui), or "auto": libsumo when this process's libsumo is
    free, else traci with a warning (a second env in the process, e.g. an evaluation env beside a training env)."""
    sumo_gui: bool = False
    """SUMO backend only: run sumo-gui (needs sumo_interface="traci" and a display)."""
    autopilot: bool = False
    """SUMO backend only: SUMO's own car-following, lane-choice and right-of-way model drives the ego (a human
    driver's vType); the actions are ignored. The human reference baseline ("sumo-driver")."""
    steering_mode: str = "lateral"
    """"lateral": steering is a lateral speed relative to the lane (both backends, the default);
    "offset": steering is a target offset from the centre of the ego's lane, in lane widths (+1 = one lane width
    right), reached with a 1 s time constant (both backends; for learned drivers: the scripted ones steer with
    lateral speeds); "angle": highway-env's native semantics, steering = wheel angle (+1 = pi/4 right; highway
    backend only)."""
    throttle_mode: str = "acceleration"
    """"acceleration": throttle is an acceleration (+1 = MAX_ACCEL, -1 = MAX_BRAKE; the paper's, the default);
    "target": throttle is a target speed as a share of the ego's lane's limit (-1 = standing, +1 = the limit),
    tracked as the scripted drivers track theirs (both backends; for learned drivers: the scripted ones, the safety
    layer and the imitation teachers use accelerations); "target-ahead": the same share of the speed the road allows
    looking ahead (the lane's limit, lower where braking at 2 m/s^2 must reach a slower next lane's limit by the
    lane's end: what the map-limit driver drives at); "acceleration-capped": the throttle is an acceleration, as in
    "acceleration", capped where it would take the ego past that look-ahead speed (the acceleration "target-ahead"'s
    +1 asks for: a speed assistant, which also brakes towards a slower lane ahead). The comfort terms then read
    the throttle of the acceleration commanded, not the target's change (sumo_env.action)."""
    target_speed_time: float = 0.5
    """Time constant (s) of the tracking of a target throttle_mode's target speed (and of "acceleration-capped"'s
    approach to its cap): the ego accelerates at (target - speed) / max(control_period, target_speed_time) within
    the acceleration limits. A longer one is a
    smoother ride for the same targets (a change of the target moves the acceleration less) and a slower
    approach to them; in (0, 10]."""
    render_size: int = 600
    """Width and height (pixels) of render_mode="rgb_array" frames."""
    render_view_radius: float = 60.0
    """Half the width (m) of the area an rgb_array frame shows around the ego."""
    reward: RewardConfig = field(default_factory=RewardConfig)
    """Reward weights and clips (a mapping of RewardConfig fields is accepted)."""

    def __post_init__(self) -> None:
        check_types(self, skip=("scenario",))
        from sumo_env.scenarios import load_scenario  # scenarios builds on this module

        object.__setattr__(self, "scenario", load_scenario(self.scenario))
        from sumo_env import backends  # the registry builds on this module

        backends.get(self.backend)
        if self.observation not in OBSERVATIONS:
            raise ConfigError(f"observation must be one of {OBSERVATIONS}, got {self.observation!r}")
        if self.coordinates not in COORDINATES:
            raise ConfigError(f"coordinates must be one of {COORDINATES}, got {self.coordinates!r}")
        if self.sumo_interface not in SUMO_INTERFACES:
            raise ConfigError(f"sumo_interface must be one of {SUMO_INTERFACES}, got {self.sumo_interface!r}")
        self._check_action_options()
        self._check_backend_options()
        if self.sumo_gui and self.sumo_interface != "traci":
            raise ConfigError("sumo_gui=True needs sumo_interface='traci' (sumo-gui is unreliable through libsumo)")
        if not (isinstance(self.neighbours, int) and 0 <= self.neighbours <= 64):
            raise ConfigError(f"neighbours must be an integer in [0, 64], got {self.neighbours!r}")
        if not self.step_length > 0:
            raise ConfigError(f"step_length must be > 0, got {self.step_length}")
        ratio = self.control_period / self.step_length
        if self.control_period <= 0 or not math.isclose(ratio, round(ratio), abs_tol=1e-6):
            raise ConfigError(
                f"control_period ({self.control_period}) must be a positive multiple of step_length ({self.step_length})"
            )
        if not 0 <= self.demand_scale <= MAX_DEMAND_SCALE:
            raise ConfigError(
                f"demand_scale must be in [0, {MAX_DEMAND_SCALE:g}] (x the scenario's demand), got {self.demand_scale}"
            )
        if self.max_episode_time is not None and not 0 < self.max_episode_time <= MAX_EPISODE_TIME:
            raise ConfigError(
                f"max_episode_time must be in (0, {MAX_EPISODE_TIME:g}] s or None (the scenario's), got {self.max_episode_time}"
            )
        if not (isinstance(self.render_size, int) and 32 <= self.render_size <= 4096):
            raise ConfigError(f"render_size must be an integer in [32, 4096], got {self.render_size!r}")
        for name in ("sensing_radius", "position_scale", "speed_scale", "max_speed", "render_view_radius"):
            if not getattr(self, name) > 0:
                raise ConfigError(f"{name} must be > 0, got {getattr(self, name)}")

    def _check_action_options(self) -> None:
        """What the action means: the steering and throttle modes, the target speed's tracking time."""
        if self.steering_mode not in STEERING_MODES:
            raise ConfigError(f"steering_mode must be one of {STEERING_MODES}, got {self.steering_mode!r}")
        if self.throttle_mode not in THROTTLE_MODES:
            raise ConfigError(f"throttle_mode must be one of {THROTTLE_MODES}, got {self.throttle_mode!r}")
        if not 0 < self.target_speed_time <= 10:
            raise ConfigError(f"target_speed_time must be in (0, 10] s, got {self.target_speed_time}")

    def _check_backend_options(self) -> None:
        """Options that only one backend understands are refused on the other, naming both."""
        from sumo_env.backends import REGISTRY

        for owner in REGISTRY.values():
            owned = [(name, getattr(self, name) != default) for name, default in owner.options.items()]
            owned += [(name, getattr(self, name) in values) for name, values in owner.option_values.items()]
            for name, foreign in owned:
                if self.backend != owner.name and foreign:
                    raise ConfigError(
                        f"option {name}={getattr(self, name)!r} is only supported by backend {owner.name!r}, "
                        f"not by backend {self.backend!r}"
                    )

    @property
    def substeps(self) -> int:
        """Simulator steps per env step."""
        return round(self.control_period / self.step_length)


def privileged_options(env_options: Mapping[str, Any]) -> list[str]:
    """The :data:`PRIVILEGED_OPTIONS` that ``env_options`` sets away from their honest defaults."""
    return sorted(
        k
        for k, honest in PRIVILEGED_OPTIONS.items()
        if k in env_options and isinstance(env_options[k], type(honest)) and env_options[k] != honest
    )


def from_mapping(cls: type[T], values: Mapping[str, Any], where: str = "") -> T:
    """Build dataclass ``cls`` from ``values``, refusing unknown keys with a one-line message."""
    if not isinstance(values, Mapping):
        raise ConfigError(f"{where or cls.__name__} must be a mapping of options, got {type(values).__name__}")
    check_keys(cls, values, where)
    return cls(**values)


def replace(config: T, **changes: Any) -> T:
    """:func:`dataclasses.replace` with the same unknown-key check as :func:`from_mapping`."""
    check_keys(type(config), changes)
    return dataclasses.replace(config, **changes)  # type: ignore[type-var]


def check_keys(cls: type, values: Mapping[str, Any], where: str = "") -> None:
    """Raise :class:`ConfigError` naming every key of ``values`` that ``cls`` has no field for."""
    known = [f.name for f in fields(cls)]
    unknown = sorted(str(k) for k in set(values) - set(known))
    if unknown:
        prefix = f"{where}." if where else ""
        raise ConfigError(
            f"unknown option{'s' if len(unknown) > 1 else ''} {', '.join(prefix + k for k in unknown)} "
            f"for {cls.__name__}; known: {', '.join(known)}"
        )


def check_types(obj: Any, where: str = "", skip: tuple[str, ...] = ()) -> None:
    """Check (and normalise) every field of the frozen dataclass ``obj`` against its annotation.

    Called from ``__post_init__``, so a config is typed however it is built (keywords, a
    mapping, YAML, TOML). Numbers: ``int`` fields take integers only (never ``True``),
    ``float`` fields integers or floats, made ``float``, and neither takes NaN or infinity;
    ``bool`` takes ``True``/``False`` only (never ``"no"`` or ``1``); ``str`` a string;
    ``tuple[str, ...]`` a list or tuple of strings; ``X | None`` also ``None``; a nested
    dataclass an instance or a mapping of its fields. Raises a one-line :class:`ConfigError`.
    """
    prefix = f"{where}." if where else ""
    for f in fields(obj):
        if f.name in skip:
            continue
        value = getattr(obj, f.name)
        checked = _checked(value, _annotation(type(obj), f.name), prefix + f.name)
        if checked is not value:
            object.__setattr__(obj, f.name, checked)


@functools.cache
def _annotation(cls: type, name: str) -> Any:
    """The evaluated annotation of field ``name`` (annotations are strings under ``from __future__ import annotations``)."""
    hint = next(f.type for f in fields(cls) if f.name == name)
    return eval(hint, vars(sys.modules[cls.__module__])) if isinstance(hint, str) else hint  # noqa: S307 - our own source


def _checked(value: Any, hint: Any, name: str) -> Any:
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        options = typing.get_args(hint)
        if value is None and type(None) in options:
            return None
        errors = []
        for option in options:
            if option is type(None):
                continue
            try:
                return _checked(value, option, name)
            except ConfigError as exc:
                errors.append(str(exc))
        raise ConfigError(errors[0] if len(errors) == 1 else f"{name}: got {value!r}, which is none of {hint}")
    if hint in (bool, int, float, str):
        return _checked_scalar(value, hint, name)
    if origin is dict or hint is dict:
        if isinstance(value, Mapping):
            return dict(value)
        raise ConfigError(f"{name} must be a mapping, got {value!r}")
    if origin is tuple:
        if isinstance(value, list | tuple):
            (item,) = {a for a in typing.get_args(hint) if a is not Ellipsis}
            return tuple(_checked(v, item, f"{name}[{i}]") for i, v in enumerate(value))
        raise ConfigError(f"{name} must be a list, got {value!r}")
    if dataclasses.is_dataclass(hint):
        if isinstance(value, hint):
            return value
        if isinstance(value, Mapping):
            return from_mapping(hint, value, where=name)
        raise ConfigError(f"{name} must be a mapping of {hint.__name__} options, got {value!r}")
    return value


def _checked_scalar(value: Any, hint: type, name: str) -> Any:
    if hint is bool:
        if isinstance(value, bool | np.bool_):
            return bool(value)
        raise ConfigError(f"{name} must be true or false, got {value!r}")
    if hint is int:
        if isinstance(value, int | np.integer) and not isinstance(value, bool | np.bool_):
            return int(value)
        raise ConfigError(f"{name} must be an integer, got {value!r}")
    if hint is float:
        if isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool | np.bool_):
            if not math.isfinite(float(value)):
                raise ConfigError(f"{name} must be a finite number, got {value!r}")
            return float(value)
        raise ConfigError(f"{name} must be a number, got {value!r}")
    if hint is str:
        if isinstance(value, str):
            return value
        raise ConfigError(f"{name} must be a string, got {value!r}")
    return value
