"""The Gymnasium environment: one fixed ``step()`` over any backend."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sumo_env import action as action_map
from sumo_env import observation
from sumo_env.backends import configure_rendering, make_backend
from sumo_env.backends.base import Backend
from sumo_env.config import EnvConfig, from_mapping
from sumo_env.errors import ConfigError, EntryBlocked, UsageError
from sumo_env.frame import Frame
from sumo_env.render import info_text, overlay_text
from sumo_env.scenarios import Scenario
from sumo_env.task import EpisodeTask

RESET_OPTIONS = ("route",)
#: An unseeded reset (training) whose entry stays blocked draws another start, this many times in all.
UNSEEDED_ENTRY_ATTEMPTS = 5


class DrivingEnv(gym.Env[np.ndarray, np.ndarray]):
    """Automated driving through a roundabout among human drivers (Yuan et al., the paper).

    **Observation** ``Box(-1, 1, (1 + neighbours, 7), float32)``: Table I features
    (presence, x, y, vx, vy, lane_heading_difference, lane_distance) of the ego, then of
    the nearest vehicles; scaling and frames in :mod:`sumo_env.observation`.

    **Action** ``Box(-1, 1, (2,), float32)`` = [throttle/brake, steering]; throttle maps to
    an acceleration in [-6, 3] m/s^2, steering to a lateral speed relative to the lane
    (+1 = 1.5 m/s to the right); see :mod:`sumo_env.action`. NaN or infinite actions raise
    :class:`~sumo_env.errors.ActionError`.

    **Reward** eq. 12 of the paper: ``0.6 R_safe + 0.25 R_efficient + 0.1 R_comfort
    + 0.05 R_energy + R_arrive``; every term is in ``info["rewards"]``, weights in
    ``reward=`` (:class:`~sumo_env.config.RewardConfig`), documented choices in
    :mod:`sumo_env.reward`.

    **Termination**: collision (reported on the step it happens), arrival at the target
    exit, running out of a lane that cannot continue the route, or leaving the road. **Truncation**: the
    scenario's ``max_time`` (or ``max_episode_time``), or SUMO teleporting the stuck ego.

    **Arguments** (``gym.make`` keywords): every field of
    :class:`~sumo_env.config.EnvConfig` (backend, scenario, neighbours, control_period,
    sumo_safety, coordinates, ...). ``backend`` may also be a
    :class:`~sumo_env.backends.base.Backend` object (tests use a fake one). Unknown
    keywords raise :class:`~sumo_env.errors.ConfigError`.

    **Reset options**: ``{"route": (entry_edge, exit_edge)}`` fixes the ego's route. An entry that stays
    blocked by traffic (a demand the road cannot carry) is :class:`~sumo_env.errors.EntryBlocked` on a
    seeded reset; an unseeded one draws another start, up to :data:`UNSEEDED_ENTRY_ATTEMPTS` times.

    **Info** per step: ``rewards``, ``ttc``, ``lane_offset``, ``lane_width``, ``heading_error``
    (rad, to the lane), ``leader_gap`` / ``leader_speed`` (vehicle ahead in the lane, None if
    none; :func:`sumo_env.frame.leader`), ``speed``, ``speed_limit``,
    ``acceleration``, ``vsp``, ``collided``, ``collision_at_fault`` (None without a collision;
    :func:`sumo_env.frame.collision_at_fault`: right of way first), ``right_of_way_violation`` (the ego entered a
    conflict area it must give way in ahead of a priority vehicle under :data:`sumo_env.frame.YIELD_GAP` s away;
    :func:`sumo_env.frame.right_of_way_violation`) and ``right_of_way_gap`` (that vehicle's seconds), ``arrived``,
    ``wrong_lane``, ``off_road``, ``teleported``,
    ``time``, ``progress``, ``x``, ``y``, ``is_success`` (arrived without collision), and at reset the
    backend's episode facts (``entry``, ``exit``, ``route``...).

    **Rendering**: ``render_mode="rgb_array"`` returns top-down frames (``render_size``
    pixels square, ``render_view_radius`` metres around the ego) on both backends, with no
    display: this project's renderer on SUMO, highway-env's own on highway-env;
    ``"human"`` opens sumo-gui following the ego (SUMO, through traci) or highway-env's
    pygame window (highway); both need a display.
    ``None`` (the default) creates nothing and costs nothing.

    **Version history**: v0 - first release.
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 2}

    def __init__(self, render_mode: str | None = None, backend: str | Backend = "sumo", **options: Any):
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ConfigError(f"render_mode {render_mode!r} is not supported; use None, 'rgb_array' or 'human'")
        self.render_mode = render_mode
        if not isinstance(backend, str) and not all(callable(getattr(backend, m, None)) for m in ("reset", "step")):
            raise ConfigError(f"backend must be 'sumo' or 'highway' (or a Backend object), got {backend!r}")
        if isinstance(backend, str):
            self.config = configure_rendering(from_mapping(EnvConfig, {"backend": backend, **options}), render_mode)
            self.backend: Backend = make_backend(self.config, self.config.scenario)
        else:  # a Backend object (tests use a fake one)
            if render_mode == "human":
                raise ConfigError("render_mode='human' needs a backend given by name (a Backend object has no window)")
            self.config = from_mapping(EnvConfig, options)
            self.backend = backend
        self.scenario: Scenario = self.backend.scenario if hasattr(self.backend, "scenario") else self.config.scenario
        self.observation_space = observation.observation_space(self.config)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.max_time = (
            self.config.max_episode_time if self.config.max_episode_time is not None else self.scenario.episode.max_time
        )
        self.metadata = {**self.metadata, "render_fps": 1.0 / self.config.control_period}
        self.task = EpisodeTask(self.config, self.max_time)
        self._closed = False
        self._last_frame: Frame | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        self._check_open()
        super().reset(seed=seed)
        options = dict(options or {})
        unknown = sorted(set(options) - set(RESET_OPTIONS))
        if unknown:
            raise ConfigError(f"unknown reset option(s) {', '.join(unknown)}; known: {', '.join(RESET_OPTIONS)}")
        route = _route_option(options.get("route"))
        for attempt in range(UNSEEDED_ENTRY_ATTEMPTS):
            try:
                frame = self.backend.reset(seed, self.np_random, route=route)
                break
            except EntryBlocked:
                if seed is not None or attempt == UNSEEDED_ENTRY_ATTEMPTS - 1:
                    raise  # a seeded episode is what it is: the caller records it (evaluate counts it as blocked)
        self._last_frame = frame
        info = self.task.begin(frame)
        info.update(self.backend.episode_info())
        self._show()
        return self._observe(frame), info

    def step(self, action: np.ndarray):
        self._check_open()
        if not self.task.running:
            raise UsageError("step() before reset() or after the episode ended: call reset()")
        applied = action_map.validate(action)
        frame = self.backend.step(self.task.command(applied))
        reward, terminated, truncated, info = self.task.score(frame, applied)
        self._last_frame = frame
        self._show()
        return self._observe(frame), reward, terminated, truncated, info

    @property
    def last_frame(self) -> Frame | None:
        """The backend's frame after the last reset or step (what privileged baselines read)."""
        return self._last_frame

    def _show(self) -> None:
        """Human mode: the backend refreshes its window after every reset and step."""
        if self.render_mode == "human":
            self.backend.show(self.config.render_size, self.config.render_view_radius)

    def _observe(self, frame: Frame) -> np.ndarray:
        return observation.observe(frame, self.config, self.backend.reference_point)

    def render(self) -> np.ndarray | None:
        """rgb_array: the backend's top-down image around the ego, with time, speed and TTC; human: None."""
        if self.render_mode != "rgb_array":
            return None
        self._check_open()
        if self._last_frame is None:
            raise UsageError("render() before reset(): call reset() first")
        frame = self._last_frame
        image = self.backend.render(self.config.render_size, self.config.render_view_radius)
        return overlay_text(image, info_text(frame.ego.speed, frame.ttc, frame.time))

    def _check_open(self) -> None:
        if self._closed:
            raise UsageError("the env is closed: make a new one")

    def close(self) -> None:
        if not self._closed:
            self.backend.close()
            self._closed = True
            self.task = EpisodeTask(self.config, self.max_time)  # no episode runs
        super().close()


def _route_option(route: Any) -> tuple[str, str] | None:
    """The ``route`` reset option checked: two different edge ids (entry, exit), or None."""
    if route is None:
        return None
    if not isinstance(route, (tuple, list)) or len(route) != 2 or not all(isinstance(edge, str) and edge for edge in route):
        raise ConfigError(f"reset option route must be (entry_edge, exit_edge), two edge ids, got {route!r}")
    if route[0] == route[1]:
        raise ConfigError(f"reset option route: the entry and the exit must differ, got {route[0]!r} twice")
    return (route[0], route[1])
