"""The MJCF scene of one world of a layout, generated from its scene description.

The scene description is the dict of ``Layout.scene(world)`` (the JSON of ``pass-through scene
--open WORLD``): the hall's walls and the racks as ``solids``, the chosen world's ``loads``, the
dock, the robots, the lidar and the simulator's steps. Nothing here places a shelf of its own:
every solid geom is one box of the description, named so that the scene check
(:mod:`delkit.mujoco.check`) can find the box the floor plan draws for it.

The robots are differential-drive bases as a TurtleBot is built: a free-floating chassis (a
cylinder of the footprint's radius, reaching above the scan plane so that the other robots'
lidars see it, as the Rust simulator's discs are seen), two wheels on hinges ``wheel_base``
apart driven by velocity actuators, a frictionless caster at the front and one at the back, and
a lidar site at the scan height. Odometry reads the wheel hinges (``jointpos`` sensors are
declared for them too); the world (:mod:`delkit.mujoco.world`) turns commanded body velocities
into wheel speeds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Iterator, Mapping
from xml.sax.saxutils import quoteattr

# Geom groups: what the lidar sees is groups 0 and 1, nothing else.
GROUP_SOLID = 0  # walls, racks, loads
GROUP_ROBOT = 1  # the robots' chassis
GROUP_DECOR = 2  # floor, dock, wheels' and casters' visuals: never a lidar return
LIDAR_GROUPS = (GROUP_SOLID, GROUP_ROBOT)

# Collision bits: the floor touches wheels and casters only; solids touch chassis only, so a
# base is stopped by its footprint, as in the Rust simulator, and never by a wheel.
_FLOOR_BITS = 1
_BODY_BITS = 2
# How far off a chassis' contacts are listed (the bumper's range), metres.
_BUMPER_RANGE = 0.01


@dataclass(frozen=True)
class Box:
    """An axis-aligned box of the floor plan, as the scene describes it (metres)."""

    kind: str
    name: str
    min_x: float
    min_y: float
    max_x: float
    max_y: float

    @property
    def centre(self) -> tuple[float, float]:
        return (0.5 * (self.min_x + self.max_x), 0.5 * (self.min_y + self.max_y))

    @property
    def half(self) -> tuple[float, float]:
        return (0.5 * (self.max_x - self.min_x), 0.5 * (self.max_y - self.min_y))

    def extent(self) -> str:
        """``x [a, b] y [c, d]``, for messages."""
        return (
            f"x [{self.min_x:.3f}, {self.max_x:.3f}] y [{self.min_y:.3f}, {self.max_y:.3f}]"
        )


@dataclass(frozen=True)
class Wheels:
    """The drive of one base: wheel radius and width, masses (kg)."""

    radius: float
    width: float
    chassis_mass: float
    wheel_mass: float
    caster_radius: float


def wheels_of(robot: Mapping[str, Any]) -> Wheels:
    """The drive a base of this footprint carries: a TurtleBot3's 33 mm wheels under a scout's
    0.18 m footprint, proportionally larger wheels and a heavier chassis under a carrier's."""
    radius = float(robot["radius"])
    scale = radius / 0.18
    return Wheels(
        radius=0.033 * scale,
        width=0.018 * scale,
        chassis_mass=1.0 * scale**3,
        wheel_mass=0.05 * scale**2,
        caster_radius=0.012 * scale,
    )


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"scene: {where} must be a number, not {type(value).__name__}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"scene: {where} = {v} is not finite")
    return v


def _box(entry: Mapping[str, Any], where: str) -> Box:
    """A scene box: ``min``/``max`` corners (the JSON of ``pass-through scene``) or, equally,
    ``centre``/``size`` with a zero ``yaw`` (the plan's boxes are axis-aligned)."""
    if not isinstance(entry, Mapping):
        raise TypeError(f"scene: {where} must be a dict, not {type(entry).__name__}")
    kind = str(entry.get("kind", ""))
    name = str(entry.get("name", where))
    if "min" in entry and "max" in entry:
        (x0, y0), (x1, y1) = entry["min"], entry["max"]
    elif "centre" in entry and "size" in entry:
        (cx, cy), (sx, sy) = entry["centre"][:2], entry["size"][:2]
        yaw = _number(entry.get("yaw", 0.0), f"{where}.yaw")
        if yaw != 0.0:
            raise ValueError(f"scene: {where} has yaw {yaw}: the plan's boxes are axis-aligned")
        x0, x1, y0, y1 = cx - sx / 2, cx + sx / 2, cy - sy / 2, cy + sy / 2
    else:
        raise KeyError(f"scene: {where} needs 'min' and 'max' (or 'centre' and 'size')")
    b = Box(
        kind,
        name,
        _number(x0, f"{where}.min[0]"),
        _number(y0, f"{where}.min[1]"),
        _number(x1, f"{where}.max[0]"),
        _number(y1, f"{where}.max[1]"),
    )
    if not (b.max_x > b.min_x and b.max_y > b.min_y):
        raise ValueError(f"scene: {where} ({name!r}) is empty: {b.extent()}")
    return b


def loads_of(scene: Mapping[str, Any]) -> list[Mapping[str, Any]]:
    """The loads of the scene's world: its ``loads``, or (a description of every world
    without one chosen) those of its ``default_world``."""
    if "loads" in scene:
        return list(scene["loads"])
    wanted = scene.get("open", scene.get("default_world"))
    for world in scene.get("worlds", []):
        if world.get("open") == wanted:
            return list(world["loads"])
    raise KeyError(f"scene: no 'loads', and no world {wanted!r} among its 'worlds'")


def _solid_entries(scene: Mapping[str, Any]) -> Iterator[tuple[str, Mapping[str, Any]]]:
    """The walls and racks with where they are in the description: ``walls`` and ``racks``
    (``Layout.scene(world)``), or the ``solids`` of the whole-layout JSON."""
    if "walls" in scene or "racks" in scene:
        for key in ("walls", "racks"):
            for i, entry in enumerate(scene.get(key, [])):
                yield f"{key}[{i}]", entry
    else:
        for i, entry in enumerate(scene["solids"]):
            yield f"solids[{i}]", entry


def placed_boxes(scene: Mapping[str, Any]) -> Iterator[tuple[str, Box]]:
    """Every box the scene places as a solid geom, with the geom's name: the walls
    ``wall_NN``, the racks ``rack_NN`` (in the order of the description), the loads
    ``load_<bay>``."""
    counts: dict[str, int] = {}
    for where, entry in _solid_entries(scene):
        b = _box(entry, where)
        kind = b.kind if b.kind in ("wall", "rack") else "solid"
        n = counts.get(kind, 0)
        counts[kind] = n + 1
        yield f"{kind}_{n:02d}", b
    for i, entry in enumerate(loads_of(scene)):
        b = _box(entry, f"loads[{i}]")
        yield f"load_{b.name}", b


def _height(scene: Mapping[str, Any], kind: str) -> float:
    # The plan is 2-D: these heights only make the scene 3-D (a ShelfD's collision mesh is
    # 2.64 m tall, Section 11); a description may carry its own under "heights".
    heights = scene.get("heights", {})
    default = {"wall": 3.0, "rack": 2.64, "load": 1.5}.get(kind, 2.0)
    return _number(heights.get(kind, default), f"heights.{kind}")


def laser_height(scene: Mapping[str, Any]) -> float:
    """The scan plane's height above the floor."""
    if "height" not in scene["lidar"]:
        raise KeyError("scene: missing 'lidar.height' (the scan plane)")
    return _number(scene["lidar"]["height"], "lidar.height")


def _period(scene: Mapping[str, Any], key: str) -> float:
    if key in scene:
        return _number(scene[key], key)
    if key in scene.get("sim", {}):
        return _number(scene["sim"][key], f"sim.{key}")
    raise KeyError(f"scene: missing {key!r}")


def physics_step(scene: Mapping[str, Any]) -> float:
    """The physics step, seconds (the Rust simulator's, carried by the scene)."""
    return _period(scene, "physics_step")


def control_period(scene: Mapping[str, Any]) -> float:
    """The control period, seconds (one world step)."""
    return _period(scene, "control_period")


#: MuJoCo steps per physics step: one, MuJoCo's timestep is the Rust simulator's physics step
#: (10 ms). The wheels' armature (see ``_robot_xml``) is what makes that stable: with bare
#: wheels the carrier driving straight at 0.5 m/s chattered at 10 ms (speed error σ 0.017 m/s,
#: turn rate σ 0.06 rad/s) and needed 5 ms; with the armature both are below 1e-4 at 10 ms.
SUBSTEPS = 1


def _f(*values: float) -> str:
    return " ".join(f"{v:.6g}" for v in values)


_COLOURS = {
    "wall": "0.62 0.62 0.66 1",
    "rack": "0.85 0.45 0.12 1",
    "solid": "0.5 0.5 0.5 1",
    "load": "0.55 0.38 0.2 1",
}
_ROBOT_COLOURS = {"scout": "0.15 0.45 0.85 1", "carrier": "0.85 0.15 0.2 1"}


def _robot_xml(robot: Mapping[str, Any], index: int, h: float) -> tuple[str, str, str]:
    """A base's body, its actuators and its sensors."""
    name = str(robot["name"])
    role = str(robot.get("role", "scout"))
    x, y, yaw = (_number(v, f"robots[{index}].start") for v in robot["start"])
    radius = _number(robot["radius"], f"robots[{index}].radius")
    base = _number(robot["wheel_base"], f"robots[{index}].wheel_base")
    if not (0 < base < 2 * radius):
        raise ValueError(
            f"scene: robots[{index}] ({name!r}): wheel_base {base} must be inside the "
            f"footprint's diameter {2 * radius}"
        )
    w = wheels_of(robot)
    colour = _ROBOT_COLOURS.get(role, "0.4 0.4 0.4 1")
    # The chassis clears the floor and reaches above the scan plane: the other lidars see it.
    bottom, top = w.radius * 0.5, h + 0.05
    chassis_z = 0.5 * (bottom + top)
    caster_x = radius - w.caster_radius - 0.02
    # The drive is a geared motor: its rotor's inertia, reflected through the gearbox, is the
    # wheel hinge's armature (three times the chassis' mass at the wheel's radius), and its
    # torque saturates where the wheel pushes with 30 % of the base's weight. Both matter to the
    # physics, not only to realism: with the bare wheels' inertia (2e-5 kg m²) the stiff
    # velocity servo and the soft contacts feed a yaw wobble (a scout slaloming at 0.45 m/s:
    # yaw rate off the wheels' by 0.57 rad/s rms, its odometry a radian off in 20 s; with the
    # armature 0.05 rad/s during 1.5 rad/s turns, 0.002 rad/s driving, 5 mrad in 20 s). The
    # saturation leaves 0.84 m/s² (the navigation asks 0.5) and is below the wheels' traction,
    # so a base pushing into a rack stalls its wheels: its encoders creep 2 cm/s, not 0.5 m/s.
    weight = (w.chassis_mass + 4 * w.wheel_mass) * 9.81
    torque = 0.3 * weight * w.radius
    armature = 3.0 * w.chassis_mass * w.radius**2
    q = quoteattr
    wheels = []
    actuators = []
    sensors = []
    for side, sy in (("left", 0.5 * base), ("right", -0.5 * base)):
        joint = f"{name}_{side}_wheel"
        # The wheel touches the floor as a sphere of its radius (one contact point, rolling
        # without the rim's extra contacts of a cylinder); the tyre drawn is a cylinder.
        wheels.append(
            f'      <body name={q(joint)} pos="{_f(0, sy, w.radius)}">\n'
            f'        <joint name={q(joint)} type="hinge" axis="0 1 0" damping="0.0005" '
            f'armature="{_f(armature)}"/>\n'
            f'        <geom name={q(joint)} type="sphere" size="{_f(w.radius)}" '
            f'mass="{_f(w.wheel_mass)}" condim="3" friction="1 0.005 0.0001" '
            f'contype="{_FLOOR_BITS}" conaffinity="0" group="{GROUP_DECOR}" rgba="0 0 0 0"/>\n'
            f'        <geom name={q(joint + "_tyre")} type="cylinder" size="{_f(w.radius, w.width / 2)}" '
            f'euler="1.5707963 0 0" mass="0" contype="0" conaffinity="0" group="{GROUP_DECOR}" '
            f'rgba="0.1 0.1 0.1 1"/>\n'
            f"      </body>"
        )
        actuators.append(
            f'    <velocity name={q(joint)} joint={q(joint)} kv="{_f(torque * 10)}" '
            f'forcerange="{_f(-torque, torque)}"/>'
        )
        sensors.append(f'    <jointpos name={q(joint + "_encoder")} joint={q(joint)}/>')
    casters = "\n".join(
        f'      <geom name={q(f"{name}_caster_{end}")} type="sphere" size="{_f(w.caster_radius)}" '
        f'pos="{_f(sx, 0, w.caster_radius)}" mass="{_f(w.wheel_mass)}" condim="1" '
        f'contype="{_FLOOR_BITS}" conaffinity="0" group="{GROUP_DECOR}" rgba="0.3 0.3 0.3 1"/>'
        for end, sx in (("front", caster_x), ("back", -caster_x))
    )
    body = (
        f'    <body name={q(name)} pos="{_f(x, y, 0)}" euler="{_f(0, 0, yaw)}">\n'
        f"      <freejoint name={q(name + '_root')}/>\n"
        f'      <geom name={q(name + "_chassis")} type="cylinder" '
        f'size="{_f(radius, (top - bottom) / 2)}" pos="{_f(0, 0, chassis_z)}" '
        f'mass="{_f(w.chassis_mass)}" contype="{_BODY_BITS}" conaffinity="{_BODY_BITS}" '
        # Contacts are listed from 1 cm off (margin) but push only on touching (gap): the
        # bumper, read once a control period, then sees a base that bounced off a rack by a
        # few millimetres as held, as it is.
        f'margin="{_f(_BUMPER_RANGE)}" gap="{_f(_BUMPER_RANGE)}" '
        f'group="{GROUP_ROBOT}" rgba="{colour}"/>\n'
        # A heading mark on the lid, for films (visual only).
        f'      <geom name={q(name + "_heading")} type="box" size="{_f(radius * 0.45, 0.015, 0.004)}" '
        f'pos="{_f(radius * 0.45, 0, top + 0.004)}" contype="0" conaffinity="0" '
        f'group="{GROUP_DECOR}" rgba="1 1 1 1"/>\n'
        f"{casters}\n"
        f'      <site name={q(name + "_lidar")} pos="{_f(0, 0, h)}" size="0.02" '
        f'rgba="1 1 0 1"/>\n'
        f'      <camera name={q(name + "_chase")} mode="trackcom" '
        f'pos="{_f(-4 * math.cos(yaw), -4 * math.sin(yaw), 3)}" '
        f'xyaxes="{_f(math.sin(yaw), -math.cos(yaw), 0, 0.6 * math.cos(yaw), 0.6 * math.sin(yaw), 0.8)}"/>\n'
        + "\n".join(wheels)
        + "\n    </body>"
    )
    return body, "\n".join(actuators), "\n".join(sensors)


def build_mjcf(scene: Mapping[str, Any]) -> str:
    """The MJCF of the scene's world: hall walls, racks, that world's loads, the dock, and the
    robots as wheeled differential-drive bases, each with a lidar site.

    ``scene`` is ``Layout.scene(world)`` (or the parsed JSON of ``pass-through scene``). The
    physics step is the Rust simulator's (``scene["sim"]["physics_step"]``), integrated in
    :data:`SUBSTEPS` MuJoCo steps. A malformed scene
    raises ``KeyError``, ``TypeError`` or ``ValueError`` naming the entry.

    Example::

        import mujoco
        model = mujoco.MjModel.from_xml_string(build_mjcf(layout.scene("t2")))
    """
    if not isinstance(scene, Mapping):
        raise TypeError(f"scene must be a dict, not {type(scene).__name__}")
    for key in ("hall", "dock", "robots", "lidar"):
        if key not in scene:
            raise KeyError(f"scene: missing {key!r}")
    h = laser_height(scene)
    dt = physics_step(scene)
    if dt <= 0:
        raise ValueError(f"scene: sim.physics_step = {dt} must be > 0")
    hall = _box(scene["hall"], "hall")
    dock = _box(scene["dock"], "dock")
    q = quoteattr
    geoms = []
    for name, b in placed_boxes(scene):
        kind = name.split("_")[0]
        height = _height(scene, kind)
        if height <= h:
            raise ValueError(
                f"scene: heights.{kind} = {height} does not reach the scan plane at {h} m"
            )
        (cx, cy), (hx, hy) = b.centre, b.half
        geoms.append(
            f'    <geom name={q(name)} type="box" pos="{_f(cx, cy, height / 2)}" '
            f'size="{_f(hx, hy, height / 2)}" contype="{_BODY_BITS}" conaffinity="{_BODY_BITS}" '
            f'group="{GROUP_SOLID}" rgba="{_COLOURS[kind]}"/>'
        )
    (hcx, hcy), (hhx, hhy) = hall.centre, hall.half
    (dcx, dcy), (dhx, dhy) = dock.centre, dock.half
    robots = [_robot_xml(r, i, h) for i, r in enumerate(scene["robots"])]
    title = f"pass-through {scene.get('open', scene.get('default_world', ''))}".strip()
    return f"""<mujoco model={q(title)}>
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{_f(dt / SUBSTEPS)}" integrator="implicitfast"/>
  <visual>
    <global offwidth="1920" offheight="1080"/>
    <quality shadowsize="4096"/>
    <map znear="0.01" zfar="200"/>
  </visual>
  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.78 0.78 0.76" rgb2="0.72 0.72 0.7" width="512" height="512"/>
    <material name="floor" texture="floor" texrepeat="{_f(hhx, hhy)}"/>
  </asset>
  <worldbody>
    <light name="sun" directional="true" pos="0 0 30" dir="0.2 0.3 -1" diffuse="0.8 0.8 0.8"/>
    <camera name="top" pos="{_f(hcx, hcy, 1.25 * max(hhx, hhy) * 2)}" xyaxes="1 0 0 0 1 0"/>
    <!-- A plane's third size is only its rendering grid's spacing: at 0.1 m a frame draws a
         320 x 520 grid of quads, four times a film frame's cost in software; 1 m is enough. -->
    <geom name="floor" type="plane" pos="{_f(hcx, hcy, 0)}" size="{_f(hhx + 1, hhy + 1, 1.0)}" material="floor" condim="1" contype="{_FLOOR_BITS}" conaffinity="{_FLOOR_BITS}" group="{GROUP_DECOR}"/>
    <geom name="dock" type="box" pos="{_f(dcx, dcy, 0.002)}" size="{_f(dhx, dhy, 0.002)}" contype="0" conaffinity="0" group="{GROUP_DECOR}" rgba="0.2 0.8 0.3 0.6"/>
{chr(10).join(geoms)}
{chr(10).join(r[0] for r in robots)}
  </worldbody>
  <actuator>
{chr(10).join(r[1] for r in robots)}
  </actuator>
  <sensor>
{chr(10).join(r[2] for r in robots)}
  </sensor>
</mujoco>
"""
