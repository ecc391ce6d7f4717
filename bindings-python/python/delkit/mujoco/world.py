"""``MujocoWorld``: the second implementation of the world interface, a MuJoCo scene of the
layout driven one control period at a time.

It is to ``delkit.warehouse.RustWorld`` what ``examples/pass-through/src/sim`` is to the Rust
executor: commands in (each robot's body velocity), observations out (odometry, bumper and,
at the lidar's rate, a scan), in the dict formats of the contract (those of Rust's
``Observation`` and ``Command`` in ``examples/pass-through/src/world.rs``). The executor cannot
tell the two apart except by what the physics does.

What it simulates as the Rust simulator does, from the numbers the scene carries: the control
period and the physics step (MuJoCo's timestep, in :data:`~delkit.mujoco.scene.SUBSTEPS`
MuJoCo steps, see there), the velocity limits (a command saturates at them, as a motor controller does),
the lidar (:class:`~delkit.mujoco.lidar.Lidar`: beams, range, rate, range noise and dropout)
and the odometry's drift model (:class:`~delkit.mujoco.odometry.WheelOdometry`); each robot's
odometry and lidar draw from their own seeded streams, so a run is reproduced by its seed. What
it simulates differently is the base: wheels on hinges, turned by velocity actuators, rolling
on a floor with friction, so that a base accelerates, can stall against a rack, and odometry
reads what the wheels turned.

The bumper reports that the base was asked to move and could not: at the end of the control
period its chassis touches something (a wall, a rack, a load, another robot) and it made less
than half the progress its command asked for during the period.
"""

from __future__ import annotations

import math
import numbers
import time as _clock
from typing import Any, Mapping, Optional, Sequence, Union

import mujoco
import numpy as np

from delkit.mujoco.check import SceneError, check_scene, scene_deviation
from delkit.mujoco.lidar import Lidar
from delkit.mujoco.odometry import WheelOdometry, wrap_angle
from delkit.mujoco.scene import _BUMPER_RANGE, SUBSTEPS, build_mjcf, control_period, wheels_of
from delkit.mujoco.scene import physics_step as physics_step_of

_TOLERANCE = 1e-9  # how close the lidar's period must be to a whole number of control periods


def _scene_of(layout: Any, open: str, seed: int, drift: bool, exact: bool) -> dict:
    """The scene description of world ``open``: ``layout.scene(open, ...)`` for a
    ``delkit.warehouse.Layout`` (its odometry models those of ``drift``/``exact``), or a scene
    dict itself (the JSON of ``pass-through scene``; with ``worlds``, its loads are taken from
    the entry for ``open``)."""
    if not isinstance(open, str):
        raise TypeError(f"open must be a bay's name (str), not {type(open).__name__}")
    if hasattr(layout, "scene") and not isinstance(layout, Mapping):
        return dict(layout.scene(open, seed=seed, drift=drift, exact=exact))
    if isinstance(layout, Mapping):
        scene = dict(layout)
        worlds = {w.get("open"): w for w in scene.get("worlds", [])}
        if worlds:
            if open not in worlds:
                raise ValueError(
                    f"unknown world {open!r}: the layout's worlds are {', '.join(worlds)}"
                )
            scene["loads"] = list(worlds[open]["loads"])
            scene["open"] = open
        elif scene.get("open") != open:
            raise ValueError(f"the scene is of world {scene.get('open')!r}, not {open!r}")
        return scene
    raise TypeError(
        "layout must be a delkit.warehouse.Layout or a scene dict, "
        f"not {type(layout).__name__}"
    )


def _seed(seed: Any) -> int:
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, not {seed!r}")
    return int(seed)


def _stream(seed: int, stream: int) -> np.random.Generator:
    """Stream ``stream`` of ``seed``: robot ``i``'s odometry draws from ``2 i``, its lidar from
    ``2 i + 1``, as in the Rust simulator (the generators differ: ChaCha8 there, PCG64 here)."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(stream,))))


class _Base:
    """One robot as the world holds it: its ids in the model, limits, drive, sensors."""

    def __init__(self, model, spec, index, seed, odometry_model, lidar_spec, noise):
        name = str(spec["name"])
        self.name = name
        try:
            self.body = model.body(name).id
            self.chassis = model.geom(f"{name}_chassis").id
            joints = [model.joint(f"{name}_{side}_wheel") for side in ("left", "right")]
            self.actuators = [model.actuator(f"{name}_{side}_wheel").id for side in ("left", "right")]
        except KeyError as e:
            raise SceneError([f"robot {name!r}: the model has no {e.args[0]}"]) from None
        self.qpos = [int(j.qposadr[0]) for j in joints]
        self.wheel_radius = wheels_of(spec).radius
        self.wheel_base = float(spec["wheel_base"])
        self.max_linear = float(spec["max_linear"])
        self.max_angular = float(spec["max_angular"])
        self.command = (0.0, 0.0)
        self.bumped = False
        start = tuple(float(v) for v in spec["start"])
        self.odometry = WheelOdometry(start, self.wheel_base, odometry_model, _stream(seed, 2 * index))
        self.lidar = Lidar(
            model, f"{name}_lidar", name, lidar_spec, _stream(seed, 2 * index + 1), noise=noise
        )

    def wheel_speeds(self) -> tuple[float, float]:
        """The wheels' angular speeds for the command, saturated at the base's limits."""
        v = min(max(self.command[0], -self.max_linear), self.max_linear)
        w = min(max(self.command[1], -self.max_angular), self.max_angular)
        half = 0.5 * w * self.wheel_base
        return ((v - half) / self.wheel_radius, (v + half) / self.wheel_radius)


_NO_NOISE = {"wheel_sigma": 0.0, "scale_bias": 0.0, "yaw_bias": 0.0}


def _odometry_model(spec: Mapping[str, Any], drift: bool, exact: bool) -> Mapping[str, Any]:
    """A robot's odometry error model: none when ``exact``; else its ``odometry_drift`` in a
    ``drift`` run where the description carries both, else its ``odometry`` (a description
    from ``Layout.scene(world, drift=...)`` carries the one chosen)."""
    if exact:
        return _NO_NOISE
    name = spec.get("name", "?")
    if drift and "odometry_drift" in spec:
        return spec["odometry_drift"]
    if "odometry" not in spec:
        raise KeyError(f"scene: robot {name!r} has no 'odometry' model")
    return spec["odometry"]


class MujocoWorld:
    """The world of ``layout`` in which ``open`` is the open bay, simulated in MuJoCo.

    ``layout`` is a ``delkit.warehouse.Layout`` (or a scene dict, the JSON of ``pass-through
    scene``); ``seed`` seeds every draw of the lidars' noise and the odometry's drift; ``drift``
    uses each robot's ``odometry_drift`` model (the report's drifted carrier, Section 8);
    ``exact`` switches noise and drift off. ``mjcf`` replaces the generated scene by an MJCF of
    one's own (with the same names): it must pass the scene check all the same.

    Raises ``SceneError`` (a ``ValueError``) when the scene fails the check of Section 9,
    ``ValueError``/``TypeError`` for an unknown world, a bad seed or a malformed scene.

    Example::

        world = MujocoWorld(Layout.default(), "t2", seed=0)
        obs = world.observe()
        obs = world.step([{"robot": 2, "linear": 0.5, "angular": 0.0}])
    """

    def __init__(
        self,
        layout: Any,
        open: str,
        seed: int = 0,
        drift: bool = False,
        exact: bool = False,
        *,
        mjcf: Optional[str] = None,
    ) -> None:
        self.seed = _seed(seed)
        #: What the world was built from (a ``Layout``, or a scene dict).
        self.layout = layout
        self.scene = _scene_of(layout, open, self.seed, bool(drift), bool(exact))
        self.open = open
        xml = build_mjcf(self.scene) if mjcf is None else mjcf
        if not isinstance(xml, str):
            raise TypeError(f"mjcf must be an MJCF string, not {type(xml).__name__}")
        self.model = mujoco.MjModel.from_xml_string(xml)
        problems = check_scene(self.model, self.scene)
        if problems:
            raise SceneError(problems)
        #: (geoms cut, largest deviation in metres) of the scene check.
        self.scene_check = scene_deviation(self.model, self.scene)
        self.data = mujoco.MjData(self.model)
        self.control_period = control_period(self.scene)
        physics_step = physics_step_of(self.scene)
        self.physics_steps = int(round(self.control_period / physics_step))
        if self.physics_steps < 1 or abs(self.physics_steps * physics_step - self.control_period) > 1e-9:
            raise ValueError(
                f"scene: sim.physics_step {physics_step} s does not divide the control period "
                f"{self.control_period} s"
            )
        if abs(self.model.opt.timestep * SUBSTEPS - physics_step) > 1e-12:
            raise ValueError(
                f"mjcf: timestep {self.model.opt.timestep} s is not the physics step "
                f"{physics_step} s / {SUBSTEPS}"
            )
        lidar = self.scene["lidar"]
        per_scan = 1.0 / (float(lidar["rate_hz"]) * self.control_period)
        if per_scan < 1.0 - _TOLERANCE or abs(per_scan - round(per_scan)) > _TOLERANCE * per_scan:
            raise ValueError(
                f"scene: the lidar's period 1/{lidar['rate_hz']} s is not a whole number of "
                f"{self.control_period} s control periods"
            )
        self.steps_per_scan = int(round(per_scan))
        self._bases = [
            _Base(self.model, spec, i, self.seed, _odometry_model(spec, drift, exact), lidar, not exact)
            for i, spec in enumerate(self.scene["robots"])
        ]
        self._by_name = {b.name: i for i, b in enumerate(self._bases)}
        self._qpos = np.array([q for b in self._bases for q in b.qpos])
        self._act = np.array([a for b in self._bases for a in b.actuators])
        self._wheel_bodies = np.array(
            [self.model.joint(f"{b.name}_{side}_wheel").bodyid[0] for b in self._bases for side in ("left", "right")]
        )
        #: Each wheel's rolling radius as calibrated at rest (the encoders' metres per radian).
        self.rolling_radius = self._calibrate()
        self._radius = self.rolling_radius
        self._chassis = np.array([b.chassis for b in self._bases])
        self._bodies = np.array([b.body for b in self._bases])
        self._marks = np.zeros(self.model.ngeom, dtype=bool)
        self._steps = 0
        #: Wall seconds spent so far: in ``step`` and ``observe`` altogether, in MuJoCo's
        #: physics (``mj_step``) and in the lidars (``mj_multiRay`` and the noise).
        self.timings = {"world": 0.0, "physics": 0.0, "lidar": 0.0}
        mujoco.mj_forward(self.model, self.data)
        self._angles = self.data.qpos[self._qpos].copy()

    # -- the world interface ------------------------------------------------------------

    @property
    def robots(self) -> int:
        """How many robots the world holds (their ids are ``0..robots``)."""
        return len(self._bases)

    @property
    def names(self) -> list[str]:
        """The robots' names, by id."""
        return [b.name for b in self._bases]

    @property
    def time(self) -> float:
        """Simulated seconds since the start (counted in whole control periods)."""
        return self._steps * self.control_period

    def observe(self) -> list[dict]:
        """Every robot's observation now, each with a fresh scan (what the robots see before
        the first step)."""
        started = _clock.perf_counter()
        out = self._observations(with_scans=True)
        self.timings["world"] += _clock.perf_counter() - started
        return out

    def step(self, commands: Sequence[Mapping[str, Any]]) -> list[dict]:
        """Applies ``commands`` (``{"robot": int, "linear": m/s, "angular": rad/s}``, kept
        until the next command for that robot), advances one control period, and returns every
        robot's observation at its end, in robot order. A malformed command (an unknown robot,
        two for one robot, a missing key, a non-finite velocity) refuses the whole step:
        nothing is applied and time does not advance."""
        started = _clock.perf_counter()
        for i, v, w in self._check(commands):
            self._bases[i].command = (v, w)
        m, d = self.model, self.data
        d.ctrl[self._act] = [s for b in self._bases for s in b.wheel_speeds()]
        # The forward distance each base is asked to make in the period (saturated).
        want = np.array(
            [min(max(b.command[0], -b.max_linear), b.max_linear) for b in self._bases]
        ) * self.control_period
        before = d.xpos[self._bodies, :2].copy()
        tick = _clock.perf_counter()
        # The whole period in one call: the physics steps of the Rust simulator, in MuJoCo.
        mujoco.mj_step(m, d, nstep=self.physics_steps * SUBSTEPS)
        self.timings["physics"] += _clock.perf_counter() - tick
        # The encoders are read once a period (a base's odometry at 20 Hz) and integrated
        # through the drift model; its noise is a random walk in distance, so reading once a
        # period draws the same spread as once a physics step.
        angles = d.qpos[self._qpos]
        rolled = ((angles - self._angles) * self._radius).tolist()
        self._angles = angles
        for k, base in enumerate(self._bases):
            base.odometry.advance(rolled[2 * k], rolled[2 * k + 1])
        bumped = np.zeros(len(self._bases), dtype=bool)
        if self._touching() is not None:
            after = d.xpos[self._bodies, :2]
            heading = d.xmat[self._bodies][:, [0, 3]]  # the body's x axis in the plane
            progress = ((after - before) * heading).sum(axis=1)
            stalled = (want != 0.0) & (progress * np.sign(want) < 0.5 * np.abs(want))
            if stalled.any():
                bumped = stalled & self._touching_ahead(np.sign(want), heading)
        for base, b in zip(self._bases, bumped):
            base.bumped = bool(b)
        self._steps += 1
        out = self._observations(with_scans=self._steps % self.steps_per_scan == 0)
        self.timings["world"] += _clock.perf_counter() - started
        return out

    def true_pose(self, robot: Union[int, str]) -> tuple[float, float, float]:
        """Ground truth: where a robot really is, ``(x, y, yaw)``. For figures, films and
        measurements only, never for the mission."""
        b = self._bases[self._index(robot)]
        x, y = self.data.xpos[b.body][:2]
        return (float(x), float(y), self._yaw(b.body))

    def odometry(self, robot: Union[int, str]) -> tuple[float, float, float]:
        """The pose a robot's odometry reports now."""
        return self._bases[self._index(robot)].odometry.pose

    # -- internals ----------------------------------------------------------------------

    def _calibrate(self) -> np.ndarray:
        """The wheels' rolling radii: the height of each wheel's centre once the bases have
        settled on the floor, in a scratch copy of the world (the world itself starts as it
        is). A tyre sinks into MuJoCo's soft contact by a fraction of a millimetre, which read
        at the nominal radius makes the encoders count 0.3 % long; a real base's odometry is
        calibrated for its rolling radius the same way, once."""
        scratch = mujoco.MjData(self.model)
        mujoco.mj_step(self.model, scratch, nstep=int(round(0.5 / self.model.opt.timestep)))
        return scratch.xpos[self._wheel_bodies, 2].copy()

    def _index(self, robot: Union[int, str]) -> int:
        if isinstance(robot, str):
            if robot not in self._by_name:
                raise ValueError(f"no robot named {robot!r}: the robots are {', '.join(self._by_name)}")
            return self._by_name[robot]
        if isinstance(robot, bool) or not isinstance(robot, numbers.Integral):
            raise TypeError(f"robot must be an id (int) or a name (str), not {type(robot).__name__}")
        if not 0 <= robot < len(self._bases):
            raise ValueError(f"robot {robot}: the world holds {len(self._bases)} robots")
        return int(robot)

    def _check(self, commands: Sequence[Mapping[str, Any]]) -> list[tuple[int, float, float]]:
        if isinstance(commands, (str, bytes, Mapping)) or not isinstance(commands, Sequence):
            raise TypeError(f"commands must be a list of dicts, not {type(commands).__name__}")
        seen: set[int] = set()
        parsed = []
        for n, c in enumerate(commands):
            if not isinstance(c, Mapping):
                raise TypeError(f"commands[{n}] must be a dict, not {type(c).__name__}")
            for key in ("robot", "linear", "angular"):
                if key not in c:
                    raise ValueError(f"commands[{n}]: missing key {key!r}")
            robot = c["robot"]
            if isinstance(robot, bool) or not isinstance(robot, numbers.Integral):
                raise TypeError(f"commands[{n}]['robot'] must be an int, not {type(robot).__name__}")
            if not 0 <= robot < len(self._bases):
                raise ValueError(
                    f"commands[{n}]['robot']: a command for robot {robot}, but the world holds "
                    f"{len(self._bases)} robots"
                )
            if robot in seen:
                raise ValueError(f"commands[{n}]['robot']: two commands for robot {robot} in one step")
            seen.add(int(robot))
            values = []
            for key in ("linear", "angular"):
                v = c[key]
                if isinstance(v, bool) or not isinstance(v, numbers.Real):
                    raise TypeError(f"commands[{n}][{key!r}] must be a number, not {type(v).__name__}")
                if not math.isfinite(v):
                    raise ValueError(f"commands[{n}][{key!r}]: robot {robot}'s velocity {v} is not finite")
                values.append(float(v))
            parsed.append((int(robot), values[0], values[1]))
        return parsed

    def _touching(self) -> Optional[np.ndarray]:
        """Which robots' chassis touch anything now, or None when none does (wheels and
        casters on the floor are the only contacts, the common case)."""
        d = self.data
        if d.ncon == 0:
            return None
        marks = self._marks
        marks[:] = False
        marks[d.contact.geom1] = True
        marks[d.contact.geom2] = True
        touching = marks[self._chassis]
        return touching if touching.any() else None

    def _touching_ahead(self, direction: np.ndarray, heading: np.ndarray) -> np.ndarray:
        """Which robots' chassis touch something on the side they are driving to (ahead when
        driving forward, behind when backing): a base backing off a rack it touches is not
        held by it."""
        d = self.data
        ahead = np.zeros(len(self._bases), dtype=bool)
        index = {g: k for k, g in enumerate(self._chassis.tolist())}
        for c in d.contact:
            if c.dist > _BUMPER_RANGE:
                continue
            for g in (c.geom1, c.geom2):
                k = index.get(int(g))
                if k is not None and direction[k] != 0.0:
                    offset = c.pos[:2] - d.xpos[self._bodies[k], :2]
                    ahead[k] |= float(offset @ heading[k]) * direction[k] > 0.0
        return ahead

    def _yaw(self, body: int) -> float:
        w, x, y, z = self.data.xquat[body]
        return wrap_angle(math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)))

    def _observations(self, with_scans: bool) -> list[dict]:
        time = self.time
        tick = _clock.perf_counter()
        scans = [b.lidar.scan(self.model, self.data) if with_scans else None for b in self._bases]
        if with_scans:
            self.timings["lidar"] += _clock.perf_counter() - tick
        return [
            {
                "robot": i,
                "time": time,
                "odometry": b.odometry.pose,
                "bumper": b.bumped,
                "scan": scan,
            }
            for i, (b, scan) in enumerate(zip(self._bases, scans))
        ]
