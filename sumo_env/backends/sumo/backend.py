"""Drive a SUMO roundabout through libsumo (or traci) and report backend-neutral frames.

Episode life cycle:

1. A seeded ``reset`` (re)starts SUMO with ``--seed``, simulates the scenario's warm-up
   and saves a small pool of traffic states (``saveState``), a few seconds apart
   (:class:`~sumo_env.backends.pool.StatePool`, shared with the highway backend).
2. Every ``reset`` loads one pool state (``loadState``, a few ms, no restart) chosen
   by the env's seeded generator. SUMO's random generator is *not* restored with the
   state, so human drivers behave differently each episode while a given seed still
   replays the same sequence of episodes; and every few resets the newest state is
   simulated on and saved over the oldest, so the traffic keeps evolving over training.
3. The ego is inserted on a random entry with a random exit, its route planned by SUMO.
   Its speed is set each simulation step from the commanded acceleration
   (``setSpeed``), its lateral motion is a sublane move (``changeSublane``) relative to
   the lane; SUMO's safe-speed and right-of-way checks are off unless
   ``sumo_safety=True``.
4. Each step reports collisions (junctions included), arrival, a lane that cannot
   continue the route, leaving the road, a teleport of the ego, and right of way: when the
   ego enters a junction link that must give way (:attr:`RoundaboutNetwork.yield_links`,
   from the junctions' request matrices), the time the nearest priority vehicle coming
   towards the conflict point needs to reach it (:attr:`~sumo_env.frame.Frame.right_of_way_gap`),
   and, on a collision there, which of the two had to give way
   (:attr:`~sumo_env.frame.Frame.collision_must_yield`); and on every step within
   :data:`~sumo_env.frame.YIELD_HORIZON` of the next such link of the route (or in it), the
   distance to its conflict point and the same priority gap
   (:attr:`~sumo_env.frame.Frame.yield_distance`, :attr:`~sumo_env.frame.Frame.yield_gap`).
"""

from __future__ import annotations

import atexit
import contextlib
import dataclasses
import hashlib
import io
import math
import os
import shutil
import subprocess
import tempfile
import warnings
import weakref
from pathlib import Path
from typing import Any

import numpy as np

from sumo_env.action import Command, integrate_speed
from sumo_env.backends.base import WRONG_LANE_HORIZON
from sumo_env.backends.pool import MAX_SIMULATOR_SEED, StatePool
from sumo_env.backends.sumo import demand
from sumo_env.backends.sumo.network import RoundaboutNetwork, check_routes_file, copy_index
from sumo_env.config import EnvConfig
from sumo_env.errors import ConfigError, EntryBlocked, ScenarioError, UsageError
from sumo_env.frame import (
    YIELD_HORIZON,
    EgoState,
    Frame,
    Neighbour,
    RoadGeometry,
    VehicleBox,
    nearest_first,
    path_ttc,
)
from sumo_env.render import TopDownRenderer
from sumo_env.scenarios import Scenario

EGO = "ego"
# traci constants (plain ints, identical in libsumo)
VAR_SPEED, VAR_POSITION, VAR_ANGLE = 0x40, 0x42, 0x43
VAR_LANE_ID, VAR_LANEPOSITION, VAR_SPEED_LAT, VAR_LANEPOSITION_LAT = 0x51, 0x56, 0x32, 0xB8
VAR_DISTANCE = 0x84
CMD_GET_VEHICLE_VARIABLE = 0xA4
EGO_VARIABLES = (
    VAR_POSITION,
    VAR_SPEED,
    VAR_ANGLE,
    VAR_SPEED_LAT,
    VAR_LANEPOSITION_LAT,
    VAR_LANE_ID,
    VAR_LANEPOSITION,
    VAR_DISTANCE,
)
NEIGHBOUR_VARIABLES = (VAR_POSITION, VAR_SPEED, VAR_ANGLE, VAR_SPEED_LAT, VAR_LANEPOSITION_LAT, VAR_LANE_ID, VAR_LANEPOSITION)

#: Speed mode with SUMO's checks off (only "disregard right of way in intersections" set).
SPEED_MODE_UNSAFE = 32
#: SUMO's default speed mode: safe speed, accel/decel bounds, right of way.
SPEED_MODE_SAFE = 31
#: No lane changes of SUMO's own; TraCI sublane requests ignore others (0) or respect their gaps (512).
LANE_CHANGE_MODE_UNSAFE = 0
LANE_CHANGE_MODE_SAFE = 512
#: SUMO's default lane-change mode: its own strategic, cooperative, speed-gain and keep-right changes.
LANE_CHANGE_MODE_AUTOPILOT = 0b011001010101

#: Give up inserting the ego after this many simulated seconds of a blocked entry.
MAX_INSERTION_WAIT = 30.0
#: Look-ahead (m) for the leader and junction foes used in the TTC.
TTC_LOOKAHEAD = 60.0


@dataclasses.dataclass(eq=False)
class Slot:
    """One controlled vehicle's episode: its SUMO id and what the backend keeps of it between steps.

    The single-ego env drives one slot (vehicle ``"ego"``); a many-slot simulation
    (:meth:`SumoBackend.spawn`, :meth:`SumoBackend.step_slots`) drives several, each with a fresh id per episode."""

    vid: str
    t0: float = 0.0
    """Simulation time at the episode's start."""
    min_gap: float = 0.0
    route_length: float = 0.0
    lane: str = ""
    """The lane at the last simulation step (entering a give-way link is detected on the change)."""
    best_lane: dict[str, tuple[float, bool, float]] = dataclasses.field(default_factory=dict)
    next_via: dict[str, str | None] = dataclasses.field(default_factory=dict)
    """This episode: the vehicle's lane -> the via lane its route takes next."""
    episode: dict[str, Any] = dataclasses.field(default_factory=dict)
    last: Frame | None = None
    """The frame of the episode's last step; None when no episode is running."""
    waiting_since: float | None = None
    """Simulation time the slot's next vehicle was added at, while it waits for a gap to enter (None otherwise)."""
    context: dict[str, dict[int, Any]] = dataclasses.field(default_factory=dict)
    context_time: float | None = None
    """The vehicles within the sensing radius (:meth:`SumoBackend._context`) and the simulation time they were read
    at (None: not read yet this episode)."""


#: The backend that holds this process's one libsumo simulation.
_LIBSUMO_OWNER: weakref.ref[SumoBackend] | None = None
#: Every open backend, closed at interpreter exit: a traci SUMO left connected complains when its peer vanishes.
_OPEN: weakref.WeakSet[SumoBackend] = weakref.WeakSet()


@atexit.register
def _close_all() -> None:
    for backend in list(_OPEN):
        backend.close()


#: Each backend's temporary folder (route file, saved states) is named after its process.
TMP_PREFIX = "sumo_env_"


def remove_stale_folders() -> None:
    """Remove the temporary folders of processes that died without cleaning up (killed with SIGKILL)."""
    for folder in Path(tempfile.gettempdir()).glob(f"{TMP_PREFIX}*_*"):
        pid = folder.name[len(TMP_PREFIX) :].split("_", 1)[0]
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            os.kill(int(pid), 0)
        except ProcessLookupError:
            shutil.rmtree(folder, ignore_errors=True)
        except PermissionError:  # another user's live process
            pass


#: Seconds the child SUMO of :meth:`SumoBackend._probe` may take for a warm-up.
PROBE_TIMEOUT = 120.0


def sumo_binary() -> str:
    """The ``sumo`` executable of the eclipse-sumo wheel."""
    import sumo as sumo_wheel

    return str(Path(sumo_wheel.SUMO_HOME) / "bin" / "sumo")


def off_road(lane_offset: float, lane_width: float, lane_left: bool, lane_right: bool) -> bool:
    """The ego's centre is beyond its lane's edge on a side with no other lane (+ offset = left)."""
    half = lane_width / 2
    return (lane_offset > half and not lane_left) or (lane_offset < -half and not lane_right)


def simulator_errors() -> tuple[type[BaseException], ...]:
    """The exception types libsumo and traci raise."""
    import libsumo
    import traci

    return (libsumo.TraCIException, traci.exceptions.TraCIException, traci.exceptions.FatalTraCIError)


class TrafficMeter:
    """What a mixed-autonomy study reads of the whole traffic, split into automated vehicles (AVs: the slots') and
    human drivers: departures, arrivals and travel times, distance and time driven, and collisions by the kinds of
    the two vehicles (each pair once, however many steps they overlap)."""

    def __init__(self, step_length: float, start: float):
        self.step_length = step_length
        self.start = start
        self.now = start
        self.departed: dict[str, float] = {}
        self.travel: dict[str, list[float]] = {"av": [], "human": []}
        self.metres = {"av": 0.0, "human": 0.0}
        self.seconds = {"av": 0.0, "human": 0.0}
        self.entered = {"av": 0, "human": 0}
        self.collisions = {"av-av": 0, "av-human": 0, "human-human": 0}
        self._pairs: set[tuple[str, str]] = set()

    def read(self, sim: Any, avs: set[str]) -> None:
        """After a simulation step: add what it did."""
        simulation, vehicle = sim.simulation, sim.vehicle
        self.now = simulation.getTime()
        for vid in simulation.getDepartedIDList():
            self.departed[vid] = self.now
            self.entered["av" if vid in avs else "human"] += 1
        for vid in simulation.getArrivedIDList():
            begun = self.departed.pop(vid, None)
            if begun is not None:
                self.travel["av" if vid in avs else "human"].append(self.now - begun)
        for vid in vehicle.getIDList():
            kind = "av" if vid in avs else "human"
            self.metres[kind] += vehicle.getSpeed(vid) * self.step_length
            self.seconds[kind] += self.step_length
        for collision in simulation.getCollisions():
            pair = tuple(sorted((collision.collider, collision.victim)))
            if pair not in self._pairs:
                self._pairs.add(pair)
                kinds = sorted("av" if vid in avs else "human" for vid in pair)
                self.collisions["-".join(kinds)] += 1


class SumoBackend:
    """A :class:`~sumo_env.backends.base.Backend` on SUMO (see module docstring)."""

    def __init__(self, config: EnvConfig, scenario: Scenario, tile_demand: tuple[float, ...] = ()):
        """``tile_demand``: on a tiled network (:func:`~sumo_env.backends.sumo.network.tile_network`), copy ``k``'s
        human demand is also multiplied by ``tile_demand[k % len(tile_demand)]`` (:class:`sumo_env.multi.MultiEgoSim`)."""
        self.config = config
        self.scenario = scenario
        self.tile_demand = tuple(tile_demand)
        self.network = RoundaboutNetwork(scenario.network, require_roundabout=scenario.roundabout)
        self.reference_point = self.network.reference_point
        self.ego_pairs = self._ego_pairs()
        self._routes: dict[tuple[str, str], tuple[str, ...]] = {}
        remove_stale_folders()
        self._tmp = tempfile.TemporaryDirectory(prefix=f"{TMP_PREFIX}{os.getpid()}_")
        tmp = Path(self._tmp.name)
        if scenario.routes is None:
            traffic = dataclasses.replace(
                scenario.traffic, vehicles_per_hour=scenario.traffic.vehicles_per_hour * config.demand_scale
            )
            pairs = list(self.network.od_pairs)
            scales = [self._tile_scale(entry) for entry, _exit in pairs] if self.tile_demand else None
            self._route_files = [demand.write_routes(tmp / "demand.rou.xml", pairs, traffic, scales)]
        else:
            check_routes_file(scenario.routes)
            ego_file = tmp / "ego.rou.xml"
            ego_file.write_text(demand.ego_type_xml())
            self._route_files = [ego_file, scenario.routes]
        self.pool = StatePool(self, scenario.episode.warmup)
        self._state_files = [tmp / f"state{i}.xml.gz" for i in range(self.pool.size)]
        self._replay = scenario.episode.restore == "replay"
        self._replay_times = [0.0] * self.pool.size
        self._sim: Any = None
        _OPEN.add(self)
        self.interface = config.sumo_interface
        """The interface the simulation runs through ("libsumo" or "traci", once started)."""
        self._seed: int | None = None
        self._lane_cache: dict[str, tuple[float, float]] = {}
        self._lane_lengths: dict[str, float] = {}
        self._ego = Slot(EGO)
        """The single-ego env's controlled vehicle (:meth:`reset`, :meth:`step`); many-slot runs have their own."""
        self._on_substep: Any = None  # a many-slot step's hook after every simulation step (departures)
        self.meter: TrafficMeter | None = None
        """While set (:meth:`start_meter`), every simulation step of the traffic is measured."""
        self._av_ids: set[str] = set()  # every controlled vehicle this simulation has had (the meter's AVs)
        self._type_sizes: dict[str, tuple[float, float]] = {}
        self._renderer: TopDownRenderer | None = None
        self._crashed_humans: set[str] = set()
        self._view_centre = self.reference_point
        self._approach: dict[str, dict[str, float]] = {}
        self._sides: dict[str, tuple[bool, bool]] = {}

    # ------------------------------------------------------------------ set-up
    def _ego_pairs(self) -> list[tuple[str, str]]:
        """(entry, exit) pairs the ego may drive, each checked to have a route."""
        wanted_entries = self.scenario.ego.entries or self.network.entries
        wanted_exits = self.scenario.ego.exits or self.network.exits
        for edge in (*wanted_entries, *wanted_exits):
            if not self.network.net.hasEdge(edge):
                raise ScenarioError(f"scenario {self.scenario.name}: ego edge {edge!r} is not in {self.network.path.name}")
        explicit = bool(self.scenario.ego.entries and self.scenario.ego.exits)
        pairs = []
        for entry in wanted_entries:
            for exit_ in wanted_exits:
                if not explicit and self.network.is_u_turn(entry, exit_):
                    continue
                if explicit:
                    self.network.route(entry, exit_)  # raises with the pair named
                    pairs.append((entry, exit_))
                elif (entry, exit_) in self.network.od_pairs:
                    pairs.append((entry, exit_))
        if not pairs:
            raise ScenarioError(f"scenario {self.scenario.name}: no entry has a route to any exit")
        return pairs

    def _sumo_args(self, seed: int) -> list[str]:
        args = [
            "-n",
            str(self.scenario.network),
            "-r",
            ",".join(str(p) for p in self._route_files),
            "--step-length",
            str(self.config.step_length),
            "--lateral-resolution",
            "0.8",
            "--collision.action",
            "warn",
            "--collision.check-junctions",
            "true",
            "--collision.mingap-factor",
            "0",
            "--time-to-teleport",
            "30",
            "--seed",
            str(seed),
            "--save-state.rng",
            "false",
            "--save-state.precision",
            "8",
            "--no-step-log",
            "true",
            "--no-warnings",
            "true",
            "--duration-log.disable",
            "true",
            # a demand beyond what an entry takes queues up for ever: drop cars waiting longer than a minute
            "--max-depart-delay",
            "60",
        ]
        return args

    # -------------------------------------------------------------- state pool (PoolHost)
    def restart(self, seed: int) -> None:
        """(Re)start SUMO with ``--seed`` (a reload after the first start) and no traffic yet."""
        global _LIBSUMO_OWNER
        seed = seed % MAX_SIMULATOR_SEED
        args = self._sumo_args(seed)
        if self._sim is None:
            self._probe(args)
            owner = _LIBSUMO_OWNER() if _LIBSUMO_OWNER is not None else None
            libsumo_free = owner is None or owner is self
            interface = self.config.sumo_interface
            if interface == "auto":
                interface = "libsumo" if libsumo_free else "traci"
                if not libsumo_free:
                    warnings.warn(
                        "sumo_env: this process's libsumo runs another env, so this one runs SUMO through traci "
                        "(8-9x slower a step); sumo_interface='libsumo' refuses instead, SubprocVecEnv avoids it",
                        stacklevel=2,
                    )
            self.interface = interface
            if interface == "libsumo":
                import libsumo

                if not libsumo_free:
                    raise ConfigError(
                        "libsumo runs one simulation per process and another env holds it: close that env first, "
                        "use sumo_interface='auto' or 'traci', or run envs in subprocesses (SubprocVecEnv)"
                    )
                libsumo.start(["sumo", *args])
                _LIBSUMO_OWNER = weakref.ref(self)
                self._sim = libsumo
            else:
                import sumo as sumo_wheel
                import traci

                binary = "sumo-gui" if self.config.sumo_gui else "sumo"
                exe = str(Path(sumo_wheel.SUMO_HOME) / "bin" / binary)
                gui = ["--start", "true", "--quit-on-end", "true"] if self.config.sumo_gui else []
                port = traci.getFreeSocketPort()
                process = subprocess.Popen([exe, *args, *gui, "--remote-port", str(port)], stdout=subprocess.DEVNULL)
                # traci.start waits a whole second before its first retry and prints every retry: connect quietly
                with contextlib.redirect_stdout(io.StringIO()):
                    self._sim = traci.connect(
                        port, numRetries=600, proc=process, waitBetweenRetries=0.05, label=f"sumo_env_{id(self)}"
                    )
        else:
            self._sim.load(args)
        self._seed = seed
        self._crashed_humans: set[str] = set()

    def _tile_scale(self, edge: str) -> float:
        k = copy_index(edge)
        if k is None:
            raise ConfigError(f"scenario {self.scenario.name}: tile_demand needs a tiled network (edge {edge!r} is in no copy)")
        return self.tile_demand[k % len(self.tile_demand)]

    def _probe(self, args: list[str]) -> None:
        """Run the warm-up once in a child SUMO before this process loads the network into libsumo: a network SUMO
        crashes on (a hand-edited file can make it segfault) then fails in the child, with a one-line error naming
        the file, instead of killing the training process. Done once per network, routes and demand on this machine
        (a marker file in the temporary folder)."""
        identity = [self.scenario.network, *([self.scenario.routes] if self.scenario.routes is not None else [])]
        try:
            key = repr(
                (
                    [(str(p), p.stat().st_size, p.stat().st_mtime_ns) for p in identity],
                    self.scenario.traffic,
                    self.config.demand_scale,
                    self.tile_demand,
                    self.config.step_length,
                    sumo_binary(),
                )
            )
        except OSError as exc:
            raise ScenarioError(f"scenario {self.scenario.name}: {exc}") from exc
        marker = Path(tempfile.gettempdir()) / "sumo_env_probed" / hashlib.sha1(key.encode()).hexdigest()
        if marker.exists():
            return
        seconds = self.pool.warmup + self.pool.spacing * self.pool.size
        try:
            done = subprocess.run(
                [sumo_binary(), *args, "--end", f"{seconds:g}"],
                capture_output=True,
                text=True,
                timeout=PROBE_TIMEOUT,
                check=False,
            )
        except subprocess.TimeoutExpired:
            raise ScenarioError(
                f"network {self.scenario.network}: SUMO did not finish a {seconds:g} s warm-up within {PROBE_TIMEOUT:g} s"
            ) from None
        except OSError as exc:
            raise ScenarioError(f"SUMO could not be started ({exc})") from exc
        said = " ".join(line.strip() for line in done.stderr.splitlines() if "rror" in line)[:300]
        code = done.returncode
        if code < 0 or code >= 128:
            number = -code if code < 0 else code - 128
            raise ScenarioError(
                f"network {self.scenario.network}: SUMO crashes on it during the warm-up (signal {number})"
                + (f": {said}" if said else "; check the file, e.g. by opening it in netedit")
            )
        if code != 0:
            raise ScenarioError(f"network {self.scenario.network}: SUMO refused it: {said or f'exit status {code}'}")
        marker.parent.mkdir(parents=True, exist_ok=True)
        marker.touch()

    def simulate(self, seconds: float) -> None:
        """Human traffic only (the pool's warm-up and refresh); collisions among humans are counted."""
        step, collisions = self._sim.simulationStep, self._sim.simulation.getCollisions
        for _ in range(round(seconds / self.config.step_length)):
            step()
            for collision in collisions():  # SUMO repeats a collision every step the cars overlap: count cars
                self._crashed_humans.update((collision.collider, collision.victim))

    def step_bare(self, max_steps: int) -> int:
        """SUMO alone: up to ``max_steps`` simulation steps with no command, frame or subscription read, until the
        ego leaves the road; returns the steps done. SUMO's own cost, for benchmarks (the ego follows its route at
        the speed last set). Call it after :meth:`reset`; the episode cannot be stepped on afterwards."""
        if self._sim is None:
            raise UsageError("step_bare() before reset(): call reset() first")
        step, ids = self._sim.simulationStep, self._sim.vehicle.getIDList
        n = 0
        while n < max_steps and self._ego.vid in ids():
            step()
            n += 1
        self._ego.last = None
        return n

    def vehicle_count(self) -> int:
        """Vehicles in the simulation now (the controlled ones included)."""
        return 0 if self._sim is None else int(self._sim.vehicle.getIDCount())

    @property
    def crashed_humans(self) -> int:
        """Human drivers involved in a collision in :meth:`simulate` (traffic without the ego) since the last restart."""
        return len(self._crashed_humans)

    def save(self, slot: int) -> None:
        if self._replay:  # keep how to get there again: the time since the restart
            self._replay_times[slot] = self._sim.simulation.getTime()
        else:
            self._sim.simulation.saveState(str(self._state_files[slot]))

    def load(self, slot: int) -> None:
        if self._replay:
            self.restart(self._seed)
            self.simulate(self._replay_times[slot] - self._sim.simulation.getTime())
        else:
            self._sim.simulation.loadState(str(self._state_files[slot]))

    # ---------------------------------------------------------------- episode
    def reset(self, seed: int | None, rng: np.random.Generator, route: tuple[str, str] | None = None) -> Frame:
        try:
            return self._reset(seed, rng, route)
        except simulator_errors() as exc:  # SUMO refused something of the scenario: a one-line error naming it
            raise ScenarioError(f"scenario {self.scenario.name}: SUMO refused it: {' '.join(str(exc).split())[:300]}") from exc

    def _reset(self, seed: int | None, rng: np.random.Generator, route: tuple[str, str] | None) -> Frame:
        self.pool.begin_episode(seed, rng)
        sim = self._sim
        slot = self._ego
        entry, exit_ = self._pick_route(rng) if route is None else route
        self._add(slot, entry, exit_)
        for _ in range(round(MAX_INSERTION_WAIT / self.config.step_length)):
            sim.simulationStep()
            if slot.vid in sim.simulation.getDepartedIDList():
                break
        else:
            with contextlib.suppress(*simulator_errors()):
                sim.vehicle.remove(slot.vid)  # still waiting to depart: the next reset starts clean
            raise EntryBlocked(
                f"scenario {self.scenario.name}: the ego could not enter {entry!r} within {MAX_INSERTION_WAIT} s "
                "(entry blocked by traffic)"
            )
        self._begin(slot)
        return slot.last

    def _pick_route(self, rng: np.random.Generator) -> tuple[str, str]:
        return self.ego_pairs[int(rng.integers(len(self.ego_pairs)))]

    def _add(self, slot: Slot, entry: str, exit_: str) -> None:
        """Add the slot's vehicle at ``entry``, bound for ``exit_``; it enters at a simulation step with room for it."""
        sim = self._sim
        edges = self._routes.get((entry, exit_))
        if edges is None:
            edges = self._routes[(entry, exit_)] = self.network.route(entry, exit_)
        route_id = f"ego_{entry}_{exit_}"
        if route_id not in sim.route.getIDList():  # known already from an earlier episode of this run
            sim.route.add(route_id, list(edges))
        sim.vehicle.add(
            slot.vid,
            route_id,
            typeID=demand.EGO_TYPE,
            depart="now",
            departLane="best",
            departPos="base",
            departSpeed=str(self.scenario.ego.depart_speed),
        )
        self._av_ids.add(slot.vid)
        slot.episode = {"entry": entry, "exit": exit_, "route": edges, "simulator_seed": self._seed}
        slot.route_length = sum(self.network.edge_length(e) for e in edges)
        slot.waiting_since = sim.simulation.getTime()

    def _take_over(self, vid: str) -> None:
        """The controller's speed and lane-change modes for vehicle ``vid`` (SUMO's own checks off, unless asked)."""
        vehicle = self._sim.vehicle
        if self.config.autopilot:  # SUMO drives the ego like one of its human drivers
            vehicle.setSpeedMode(vid, SPEED_MODE_SAFE)
            vehicle.setLaneChangeMode(vid, LANE_CHANGE_MODE_AUTOPILOT)
            for setter, value in (("setAccel", 2.6), ("setDecel", 4.5), ("setEmergencyDecel", 9.0)):
                getattr(vehicle, setter)(vid, value)  # SUMO's passenger-car defaults, as its humans have
        else:
            safety = self.config.sumo_safety
            vehicle.setSpeedMode(vid, SPEED_MODE_SAFE if safety else SPEED_MODE_UNSAFE)
            vehicle.setLaneChangeMode(vid, LANE_CHANGE_MODE_SAFE if safety else LANE_CHANGE_MODE_UNSAFE)

    def _begin(self, slot: Slot) -> None:
        """The slot's vehicle has entered: hand it to the controller and take its first frame."""
        sim = self._sim
        vid = slot.vid
        slot.t0 = slot.waiting_since if slot.waiting_since is not None else sim.simulation.getTime()  # the wait counts
        slot.waiting_since = None
        self._take_over(vid)
        if self.config.sumo_gui:
            sim.gui.trackVehicle("View #0", vid)
            sim.gui.setZoom("View #0", 800)
        sim.vehicle.subscribe(vid, EGO_VARIABLES)
        slot.context_time = None  # a restored state can repeat a simulation time: nothing read before counts
        slot.best_lane.clear()
        slot.next_via.clear()
        slot.min_gap = sim.vehicle.getMinGap(vid)
        slot.lane = sim.vehicle.getSubscriptionResults(vid)[VAR_LANE_ID]
        slot.last = self._frame(slot, collided=False)

    def step(self, command: Command) -> Frame:
        if self._ego.last is None:
            raise UsageError("step() after the episode ended: call reset()")
        return self._advance({self._ego: command}, single=True)[self._ego]

    # ------------------------------------------------------------ many slots
    def start_slots(self, seed: int) -> None:
        """A many-slot simulation: (re)start SUMO with ``seed`` and simulate the scenario's warm-up of human traffic
        (no state pool: the traffic never restarts while the slots' episodes come and go)."""
        self.restart(seed)
        self.pool.seed = None  # a later single-ego reset re-fills the pool
        self.simulate(self.pool.warmup)

    def spawn(self, slot: Slot, route: tuple[str, str]) -> None:
        """Add ``slot``'s next vehicle (id ``slot.vid``, new for each episode) at ``route``'s entry: it waits for
        a gap, and its episode begins at the end of the control period it enters in (:meth:`step_slots`)."""
        if slot.last is not None or slot.waiting_since is not None:
            raise UsageError(f"slot {slot.vid!r} is still driving or waiting to enter")
        self._add(slot, *route)

    def end_slot(self, slot: Slot) -> None:
        """``slot``'s episode is over, by the backend's account or the task's (a time-out): its vehicle leaves the
        road if it is still on it."""
        if slot.vid in self._sim.vehicle.getIDList():
            self._remove(slot)
        slot.last = None

    def _remove(self, slot: Slot) -> None:
        """Take a slot's vehicle off the road, its subscriptions first (libsumo's next step fails on a subscription
        of a vehicle removed through it)."""
        vehicle = self._sim.vehicle
        if self.meter is not None:  # an episode that ends off its route is no trip
            self.meter.departed.pop(slot.vid, None)
        with contextlib.suppress(*simulator_errors()):
            vehicle.unsubscribe(slot.vid)
            vehicle.remove(slot.vid)

    def start_meter(self) -> TrafficMeter:
        """Measure the traffic from now on (every simulation step of :meth:`step_slots`): a mixed-autonomy study."""
        self.meter = TrafficMeter(self.config.step_length, self._sim.simulation.getTime())
        return self.meter

    def withdraw(self, slot: Slot) -> None:
        """Take a waiting slot's vehicle off the entry it could not enter (the caller spawns it elsewhere)."""
        with contextlib.suppress(*simulator_errors()):
            self._sim.vehicle.remove(slot.vid)  # not on the road yet: no subscriptions
        slot.waiting_since = None

    def waited(self, slot: Slot) -> float:
        """Seconds ``slot``'s vehicle has waited to enter (0 when it is not waiting)."""
        return 0.0 if slot.waiting_since is None else self._sim.simulation.getTime() - slot.waiting_since

    def step_slots(self, commands: dict[Slot, Command], waiting: list[Slot]) -> tuple[dict[Slot, Frame], list[Slot]]:
        """One control period of a many-slot simulation: (the frame of each commanded slot, the ``waiting`` slots
        whose vehicle entered: their first frame is ``slot.last``). A vehicle that enters keeps its depart speed (in
        the controller's modes) for the rest of the period it entered in, as the single-ego env's ego starts; its
        episode begins at the end of that period."""
        entered = {slot.vid: slot for slot in waiting}
        departed: set[str] = set()

        def hold() -> None:
            for vid in self._sim.simulation.getDepartedIDList():
                if vid in entered:
                    departed.add(vid)
                    self._take_over(vid)
                    if not self.config.autopilot:
                        self._sim.vehicle.setSpeed(vid, self._sim.vehicle.getSpeed(vid))

        if entered:
            self._on_substep = hold
        try:
            frames = self._advance(commands)
        finally:
            self._on_substep = None
        began = [slot for vid, slot in entered.items() if vid in departed]
        for slot in began:
            self._begin(slot)
        return frames, began

    def _advance(self, commands: dict[Slot, Command], single: bool = False) -> dict[Slot, Frame]:
        """One control period: every slot in ``commands`` (each with a running episode) driven by its command.

        Returns each slot's frame after it; a slot whose episode ended (collision, arrival, teleport, wrong lane, off
        the road) has ``last`` None. ``single`` (the single-ego env) stops the clock at the substep the ego's episode
        ends in; a many-slot simulation keeps the clock running for the others, and removes a crashed or stranded
        vehicle from the road (its episode is over)."""
        sim = self._sim
        vehicle = sim.vehicle
        dt = self.config.step_length
        autopilot = self.config.autopilot
        yield_links = self.network.yield_links
        running = {slot.vid: slot for slot in commands}
        speed0 = {slot: slot.last.ego.speed for slot in commands}
        speed = dict(speed0)
        gap = dict.fromkeys(commands, math.inf)
        frames: dict[Slot, Frame] = {}
        if not autopilot:
            for slot, command in commands.items():
                vehicle.changeSublane(slot.vid, command.lateral_speed * self.config.control_period)
        for _ in range(self.config.substeps):
            if not autopilot:
                for slot in running.values():
                    speed[slot] = integrate_speed(speed[slot], commands[slot].acceleration, dt, self.config.max_speed)
                    vehicle.setSpeed(slot.vid, speed[slot])
            sim.simulationStep()
            if self._on_substep is not None:
                self._on_substep()
            if self.meter is not None:
                self.meter.read(sim, self._av_ids)
            self._events(running, frames, speed0, gap, single)
            if single and not running:
                break
            if yield_links:
                self._track_give_way(running, gap)
        for slot in running.values():
            frames[slot] = self._frame(slot, False, speed0=speed0[slot], gap=gap[slot])
        for slot, frame in frames.items():
            ended = frame.collided or frame.arrived or frame.teleported or frame.wrong_lane or frame.off_road
            if ended and not (frame.arrived or frame.teleported):
                slot.last = None
                if not single and not frame.collided:
                    self._remove(slot)  # a wrong lane or off the road: the vehicle's episode is over
            elif not ended:
                slot.last = frame
        return frames

    def _events(
        self, running: dict[str, Slot], frames: dict[Slot, Frame], speed0: dict[Slot, float], gap: dict[Slot, float], single: bool
    ) -> None:
        """After a simulation step: the slots whose vehicle collided, arrived or was teleported leave ``running``,
        with their last frame in ``frames``."""
        sim = self._sim
        simulation = sim.simulation
        partners: dict[Slot, str] = {}
        for collision in simulation.getCollisions():
            for vid, other in ((collision.collider, collision.victim), (collision.victim, collision.collider)):
                if vid in running and running[vid] not in partners:
                    partners[running[vid]] = other
        arrived = set(simulation.getArrivedIDList()).intersection(running)
        teleported = set(simulation.getStartingTeleportIDList()).intersection(running)
        for vid in sorted(arrived | teleported):  # the vehicle has left the simulation: its last seen state stands
            slot = running.pop(vid)
            collided = partners.pop(slot, None) is not None
            last = slot.last
            frames[slot] = Frame(
                time=simulation.getTime() - slot.t0,
                ego=last.ego,
                neighbours=last.neighbours,
                ttc=math.inf,
                collided=collided,
                arrived=vid in arrived,
                teleported=vid in teleported,
                progress=slot.route_length if vid in arrived else last.progress,
                route_length=slot.route_length,
            )
            slot.last = None
        for slot, partner in partners.items():
            del running[slot.vid]
            frames[slot] = self._frame(slot, True, speed0=speed0[slot], partner=partner, gap=gap[slot])
        if not single:  # the crashed vehicles leave the road (their episodes are over); the clock runs on
            for slot in partners:
                self._remove(slot)

    def _track_give_way(self, running: dict[str, Slot], gap: dict[Slot, float]) -> None:
        """After a simulation step: a running slot that has just entered a conflict area it must give way in records
        the priority gap it entered with (the smallest over the control period)."""
        vehicle = self._sim.vehicle
        yield_links = self.network.yield_links
        for slot in running.values():
            ego = vehicle.getSubscriptionResults(slot.vid)
            lane = ego[VAR_LANE_ID]
            if lane != slot.lane and lane in yield_links:
                to_conflict = self._lane_length(lane) - ego[VAR_LANEPOSITION]
                gap[slot] = min(gap[slot], self._priority_gap(slot, lane, to_conflict))
            slot.lane = lane

    # ------------------------------------------------------------ right of way
    def _approach_lanes(self, via: str) -> dict[str, float]:
        """For a via lane that must yield: every lane a priority vehicle can be on, coming towards the conflict point,
        -> the metres from that lane's end to the conflict point (the end of the priority link's via lane, where the
        two paths have joined). The priority links' via and incoming lanes, and the lanes feeding those."""
        table = self._approach.get(via)
        if table is None:
            table = {}

            def add(lane: str, base: float) -> None:
                table[lane] = min(base, table.get(lane, math.inf))

            for from_lane, p_via in self.network.yield_links[via]:
                add(p_via, 0.0)
                to_from = self._lane_length(p_via)
                add(from_lane, to_from)
                to_upstream = to_from + self._lane_length(from_lane)
                for up_lane, up_via in self.network.incoming_lanes(from_lane):
                    add(up_via, to_upstream)
                    add(up_lane, to_upstream + self._lane_length(up_via))
            self._approach[via] = table
        return table

    def _context(self, slot: Slot) -> dict[str, dict[int, Any]]:
        """The vehicles within the sensing radius of ``slot``'s vehicle now (the vehicle itself among them): id ->
        :data:`NEIGHBOUR_VARIABLES`.

        Read on demand, once per simulation time: a context subscription answers when it is made, and one kept
        open is evaluated by SUMO at every simulation step (about 16-25 us a subscription a step here, on the roundabout
        and its tiled copies), where the env reads it once a control period (every :attr:`config.substeps` steps)
        and within a period only at the step a slot enters a give-way link. The values are those a kept
        subscription would give at the same step."""
        now = self._sim.simulation.getTime()
        if slot.context_time != now:
            vehicle = self._sim.vehicle
            radius = self.config.sensing_radius
            vehicle.subscribeContext(slot.vid, CMD_GET_VEHICLE_VARIABLE, radius, NEIGHBOUR_VARIABLES)
            slot.context = dict(vehicle.getContextSubscriptionResults(slot.vid))  # traci reuses its own
            vehicle.unsubscribeContext(slot.vid, CMD_GET_VEHICLE_VARIABLE, radius)
            slot.context_time = now
        return slot.context

    def _priority_vias(self, via: str) -> set[str]:
        """The via lanes of the connections that ``via`` (a yielding connection's) must give way to."""
        return {p_via for _lane, p_via in self.network.yield_links[via]}

    def _priority_gap(self, slot: Slot, via: str, to_conflict: float) -> float:
        """Seconds the nearest priority vehicle behind the ego (``to_conflict`` metres from the conflict point of
        ``via`` along its path) needs to reach that point."""
        approach = self._approach_lanes(via)
        priority_vias = self._priority_vias(via)
        gap = math.inf
        for vid, v in self._context(slot).items():
            lane = v[VAR_LANE_ID]
            base = approach.get(lane) if vid != slot.vid else None
            if base is None:
                continue
            distance = base + self._lane_length(lane) - v[VAR_LANEPOSITION]
            if distance <= to_conflict:  # it reaches the conflict point before the ego: the ego follows it
                continue
            if lane not in priority_vias and not self._passes(vid, priority_vias):
                continue  # it turns off before the conflict (a ring car taking this exit)
            gap = min(gap, distance / max(float(v[VAR_SPEED]), 0.1))
        return gap

    def _give_way_ahead(self, slot: Slot, lane: str, to_end: float) -> tuple[float, float]:
        """(:attr:`~sumo_env.frame.Frame.yield_distance`, :attr:`~sumo_env.frame.Frame.yield_gap`) of the ego on
        ``lane``, ``to_end`` metres before the lane's end."""
        links = self.network.yield_links
        if lane in links:  # inside the conflict area already
            return to_end, self._priority_gap(slot, lane, to_end)
        if to_end > YIELD_HORIZON or not links:
            return math.inf, math.inf
        if lane not in slot.next_via:
            nxt = self._sim.vehicle.getNextLinks(slot.vid)
            slot.next_via[lane] = nxt[0][4] if nxt and nxt[0][4] else None
        via = slot.next_via[lane]
        if via is None or via not in links:
            return math.inf, math.inf
        to_conflict = to_end + self._lane_length(via)
        return to_conflict, self._priority_gap(slot, via, to_conflict)

    def _passes(self, vid: str, vias: set[str]) -> bool:
        """Whether vehicle ``vid``'s next junction links (its next two) go through one of the via lanes ``vias``."""
        try:
            links = self._sim.vehicle.getNextLinks(vid)[:2]
        except simulator_errors():  # seen at the last simulation step, taken off the road since (a crashed AV)
            return False
        return any(link[4] in vias for link in links)

    def _collision_must_yield(self, slot: Slot, partner: str | None, ego_lane: str) -> bool | None:
        """Whether the ego had to give way to ``partner`` (True), ``partner`` to the ego (False), or neither (None)."""
        if partner is None:
            return None
        try:
            other_lane = self._sim.vehicle.getLaneID(partner)
        except simulator_errors():  # the other car is gone already
            return None
        links = self.network.yield_links
        if ego_lane in links and other_lane in self._approach_lanes(ego_lane):
            vias = self._priority_vias(ego_lane)
            if other_lane in vias or self._passes(partner, vias):
                return True
        if other_lane in links and ego_lane in self._approach_lanes(other_lane):
            vias = self._priority_vias(other_lane)
            if ego_lane in vias or self._passes(slot.vid, vias):
                return False
        return None

    def _frame(
        self, slot: Slot, collided: bool, speed0: float | None = None, partner: str | None = None, gap: float = math.inf
    ) -> Frame:
        """The frame of the ego still on the road; acceleration over the control period from ``speed0`` (0 at reset)."""
        sim = self._sim
        ego = sim.vehicle.getSubscriptionResults(slot.vid)
        context = self._context(slot)
        x, y = ego[VAR_POSITION]
        speed = ego[VAR_SPEED]
        lane = ego[VAR_LANE_ID]
        lane_width, speed_limit = self._lane(lane)
        lateral_speed = ego[VAR_SPEED_LAT]
        lane_offset = ego[VAR_LANEPOSITION_LAT]
        shift, continues, next_limit = self._best_lane(slot, lane)
        heading = math.radians(90.0 - ego[VAR_ANGLE])
        acceleration = 0.0 if speed0 is None else (speed - speed0) / self.config.control_period
        ego_state = EgoState(
            x=x,
            y=y,
            speed=speed,
            heading=heading,
            acceleration=acceleration,
            lane_offset=lane_offset,
            lane_width=lane_width,
            lane_heading_difference=math.atan2(lateral_speed, speed) if speed > 1e-3 else 0.0,
            route_lane_offset=lane_offset + shift * lane_width,
            speed_limit=speed_limit,
            next_speed_limit=next_limit,
            lane_end_distance=max(0.0, self._lane_length(lane) - ego[VAR_LANEPOSITION]),
        )
        wrong_lane = False
        if not continues:
            wrong_lane = ego_state.lane_end_distance < max(2.0, speed * WRONG_LANE_HORIZON)
        neighbours = self._neighbours(context, x, y, slot.vid)
        side = self._lane_side(lane)
        yield_distance, yield_gap = self._give_way_ahead(slot, lane, ego_state.lane_end_distance)
        ttc, leader_gap, leader_closing = self._ttc(slot, context, speed)
        return Frame(
            time=sim.simulation.getTime() - slot.t0,
            ego=ego_state,
            neighbours=neighbours,
            ttc=0.0 if collided else min(ttc, path_ttc(ego_state, neighbours, TTC_LOOKAHEAD)),
            leader_gap=leader_gap,
            leader_closing=leader_closing,
            collided=collided,
            wrong_lane=wrong_lane,
            off_road=off_road(lane_offset, lane_width, *side),
            progress=ego[VAR_DISTANCE],
            route_length=slot.route_length,
            right_of_way_gap=gap,
            collision_must_yield=self._collision_must_yield(slot, partner, lane) if collided else None,
            yield_distance=yield_distance,
            yield_gap=yield_gap,
        )

    def _lane_side(self, lane: str) -> tuple[bool, bool]:
        """(a lane to the left of ``lane``, a lane to the right): where a lateral offset beyond the lane is still road."""
        sides = self._sides.get(lane)
        if sides is None:
            if lane.startswith(":"):  # inside a junction: its whole area is road
                sides = (True, True)
            else:
                edge_id, _, index = lane.rpartition("_")
                i = int(index) if index.isdigit() else 0
                sides = (i < self._sim.edge.getLaneNumber(edge_id) - 1, i > 0)  # SUMO numbers lanes from the right
            self._sides[lane] = sides
        return sides

    def _lane_length(self, lane: str) -> float:
        length = self._lane_lengths.get(lane)
        if length is None:
            length = self._lane_lengths[lane] = self._sim.lane.getLength(lane)
        return length

    def _lane(self, lane: str) -> tuple[float, float]:
        cached = self._lane_cache.get(lane)
        if cached is None:
            cached = (self._sim.lane.getWidth(lane), self._sim.lane.getMaxSpeed(lane))
            self._lane_cache[lane] = cached
        return cached

    def _best_lane(self, slot: Slot, lane: str) -> tuple[float, bool, float]:
        """(lanes to shift left to reach a lane continuing the route, current lane continues, the next lane's limit)."""
        cached = slot.best_lane.get(lane)
        if cached is None:
            best = self._sim.vehicle.getBestLanes(slot.vid)
            ids = [b[0] for b in best]
            if lane not in ids:  # internal junction lane: follows its connection
                links = self._sim.lane.getLinks(lane)
                cached = (0.0, True, self._lane(links[0][0])[1] if links else self._lane(lane)[1])
            else:
                here = ids.index(lane)
                following = [ln for ln in best[here][5] if ln != lane]  # the lanes ahead, this one first
                next_limit = self._lane(following[0])[1] if following else self._lane(lane)[1]
                continuing = [i for i, b in enumerate(best) if b[4]]
                if best[here][4] or not continuing:
                    cached = (0.0, bool(best[here][4]), next_limit)
                else:
                    target = min(continuing, key=lambda i: abs(i - here))
                    cached = (float(here - target), False, next_limit)
            slot.best_lane[lane] = cached
        return cached

    def _neighbours(self, context: dict[str, dict[int, Any]], x: float, y: float, own: str) -> tuple[Neighbour, ...]:
        rows = []
        for vid, v in context.items():
            if vid == own:
                continue
            px, py = v[VAR_POSITION]
            speed = v[VAR_SPEED]
            heading = math.radians(90.0 - v[VAR_ANGLE])
            lateral = v[VAR_SPEED_LAT]
            rows.append(
                (
                    px,
                    py,
                    speed * math.cos(heading),
                    speed * math.sin(heading),
                    math.atan2(lateral, speed) if speed > 1e-3 else 0.0,
                    v[VAR_LANEPOSITION_LAT],
                    math.hypot(px - x, py - y),
                    heading,
                )
            )
        rows.sort(key=nearest_first)
        return tuple(rows)

    def _speed_of(self, context: dict[str, dict[int, Any]], vid: str) -> float:
        seen = context.get(vid)
        return float(seen[VAR_SPEED]) if seen is not None else float(self._sim.vehicle.getSpeed(vid))

    def _ttc(self, slot: Slot, context: dict[str, dict[int, Any]], speed: float) -> tuple[float, float, float]:
        """Min of the leader's TTC and the junction foes' (time until both occupy the conflict area), with the
        leader's bumper gap (inf without one) and closing speed (:attr:`Frame.leader_gap`, ``leader_closing``)."""
        vehicle = self._sim.vehicle
        ttc, leader_gap, leader_closing = math.inf, math.inf, 0.0
        leader = vehicle.getLeader(slot.vid, TTC_LOOKAHEAD)
        if leader and leader[0]:
            gap = leader[1] + slot.min_gap
            closing = speed - self._speed_of(context, leader[0])
            leader_gap, leader_closing = max(0.0, gap), closing
            if closing > 1e-6:
                ttc = max(0.0, gap) / closing
        if speed > 0.1:
            for foe in vehicle.getJunctionFoes(slot.vid, TTC_LOOKAHEAD):
                foe_id, ego_dist, foe_dist, ego_exit, foe_exit = foe[:5]
                if ego_dist < 0 and ego_exit < 0:
                    continue
                foe_speed = self._speed_of(context, foe_id)
                ego_in, ego_out = max(0.0, ego_dist) / speed, max(0.0, ego_exit) / speed
                if foe_speed > 0.1:
                    foe_in, foe_out = max(0.0, foe_dist) / foe_speed, max(0.0, foe_exit) / foe_speed
                elif foe_dist <= 0 <= foe_exit:  # standing inside the conflict area
                    foe_in, foe_out = 0.0, math.inf
                else:
                    continue
                if ego_in <= foe_out and foe_in <= ego_out:
                    ttc = min(ttc, max(ego_in, foe_in))
        return ttc, leader_gap, leader_closing

    def episode_info(self) -> dict[str, Any]:
        return dict(self._ego.episode)

    # ---------------------------------------------------------------- rendering
    def road_geometry(self) -> RoadGeometry:
        net = self.network.net
        lanes = [(np.array(lane.getShape()), float(lane.getWidth())) for edge in net.getEdges() for lane in edge.getLanes()]
        areas = [np.array(node.getShape()) for node in net.getNodes() if len(node.getShape()) >= 3]
        return RoadGeometry(lanes=lanes, areas=areas)

    def render(self, size: int, view_radius: float) -> np.ndarray:
        """This project's top-down image (:mod:`sumo_env.render`): the network, every vehicle, the target exit."""
        if self._sim is None:
            raise UsageError("render() before reset(): call reset() first")
        if self._renderer is None or (self._renderer.size, self._renderer.view_radius) != (size, view_radius):
            self._renderer = TopDownRenderer(self.road_geometry(), size, view_radius)
        boxes = self._vehicle_boxes()
        ego = next((b for b in boxes if b.ego), None)  # the ego's box centre (SUMO reports its front bumper)
        if ego is not None:
            self._view_centre = (ego.x, ego.y)  # kept for the image after the ego has left (arrival)
        return self._renderer.draw(boxes, centre=self._view_centre, target=self._target_shape())

    def show(self, size: int, view_radius: float) -> None:
        """Human mode: sumo-gui tracks the ego by itself."""

    def _vehicle_boxes(self) -> list[VehicleBox]:
        vehicle = self._sim.vehicle
        boxes = []
        for vid in vehicle.getIDList():
            x, y = vehicle.getPosition(vid)  # SUMO's position is the front bumper's centre
            heading = math.radians(90.0 - vehicle.getAngle(vid))
            type_id = vehicle.getTypeID(vid)
            size = self._type_sizes.get(type_id)
            if size is None:
                size = self._type_sizes[type_id] = (vehicle.getLength(vid), vehicle.getWidth(vid))
            length, width = size
            cx, cy = x - 0.5 * length * math.cos(heading), y - 0.5 * length * math.sin(heading)
            boxes.append(VehicleBox(cx, cy, heading, length, width, ego=vid == EGO))
        return boxes

    def _target_shape(self) -> np.ndarray | None:
        exit_edge = self._ego.episode.get("exit")
        if not exit_edge:
            return None
        return np.array(self.network.net.getEdge(exit_edge).getLanes()[0].getShape())

    def close(self) -> None:
        global _LIBSUMO_OWNER
        if _LIBSUMO_OWNER is not None and _LIBSUMO_OWNER() is self:
            _LIBSUMO_OWNER = None
        if self._sim is not None:
            try:
                self._sim.close()
            except Exception:  # noqa: BLE001 - closing a dead connection is not an error
                pass
            self._sim = None
        self._tmp.cleanup()
