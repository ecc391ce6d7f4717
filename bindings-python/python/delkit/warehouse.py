"""The report's pass-through mission from Python: the layout, the worlds, the executor, a run.

``Layout`` is the one layout file everything physical derives from (``Layout.default()`` is the
report's floor, embedded in the wheel; ``Layout.load(path)`` reads another and raises
``delkit.LayoutError`` with ``file:line:col`` for a bad one). ``RustWorld`` is the Rust
simulator behind the world interface and ``delkit.mujoco.MujocoWorld`` the MuJoCo one; both
take command dicts and answer observation dicts. ``Mission`` is the executor: it is given the
observations alone and answers the commands, advancing the epistemic model by what its robots'
own maps decide. ``run`` drives one world to the end of the mission in one Python loop::

    obs = world.observe()
    while True:
        cmds = mission.step(obs)
        if mission.finished:
            break
        obs = world.step(cmds)

and returns the ``summary.json`` fields (``reached_goal``, ``crossed_bay``, ``route_m``,
``sim_s``, ``wall_s``, ``disagreements``, ``contradictions``, ``reason`` …).
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any, Dict, Optional, Tuple, Union

from delkit import _lib

try:  # Python 3.9 has TypedDict in typing; numpy's typing is only for the annotations.
    from typing import TypedDict
except ImportError:  # pragma: no cover
    TypedDict = dict  # type: ignore[assignment,misc]

Layout = _lib.warehouse.Layout
RustWorld = _lib.warehouse.RustWorld
Mission = _lib.warehouse.Mission



class Scan(TypedDict):
    """A lidar scan in the robot's frame: beam ``i`` at ``angle_min + i * angle_increment``,
    ``ranges`` a float32 array with +inf for no return and 0.0 for a dropped beam."""

    angle_min: float
    angle_increment: float
    range_min: float
    range_max: float
    ranges: Any


class Observation(TypedDict):
    """What one robot's software receives each control period (Rust's ``Observation``)."""

    robot: int
    time: float
    odometry: Tuple[float, float, float]
    bumper: bool
    scan: Optional[Scan]


class Command(TypedDict):
    """What one robot's software sends: its body velocity until the next command."""

    robot: int
    linear: float
    angular: float


#: The worlds ``run`` can drive, by backend name.
BACKENDS = ("rust", "mujoco")

#: The keys of ``summary.json`` every run returns.
SUMMARY_KEYS = (
    "reached_goal",
    "crossed_bay",
    "route_m",
    "sim_s",
    "wall_s",
    "disagreements",
    "contradictions",
    "reason",
)

__all__ = [
    "BACKENDS",
    "Command",
    "Layout",
    "Mission",
    "Observation",
    "RustWorld",
    "SUMMARY_KEYS",
    "Scan",
    "make_world",
    "run",
]

# The mission's own default limit (MissionConfig's), used for the progress bar's length.
_DEFAULT_TIME_LIMIT = 600.0
# A world whose clock has not advanced for this many steps is broken, not slow.
_STALLED_STEPS = 100


def _layout(layout: Union[None, str, "os.PathLike[str]", Any]) -> Any:
    if layout is None:
        return Layout.default()
    if isinstance(layout, Layout):
        return layout
    if isinstance(layout, (str, os.PathLike)):
        return Layout.load(layout)
    raise TypeError(f"layout: expected a Layout, a path or None, got {type(layout).__name__}")


def make_world(
    layout: Any, open: str, backend: str = "rust", *, seed: int = 0, drift: bool = False
) -> Any:
    """The world ``open`` of ``layout`` on ``backend`` (``"rust"`` or ``"mujoco"``).

    The MuJoCo backend is imported only when asked for, so that ``delkit.warehouse`` works
    without MuJoCo installed.
    """
    if backend == "rust":
        return RustWorld(layout, open, seed=seed, drift=drift)
    if backend == "mujoco":
        from delkit.mujoco import MujocoWorld

        return MujocoWorld(layout, open, seed=seed, drift=drift)
    raise ValueError(f"backend: {backend!r} is not one of {', '.join(map(repr, BACKENDS))}")


def _progress_bar(enabled: bool, total: float, description: str) -> Any:
    if not enabled:
        return None
    from tqdm.auto import tqdm

    return tqdm(
        total=round(total, 1),
        desc=description,
        unit="sim s",
        bar_format="{l_bar}{bar}| {n:.1f}/{total:.0f} sim s [{elapsed}<{remaining}]{postfix}",
        leave=True,
    )


def run(
    open: str = "t2",
    backend: str = "rust",
    seed: int = 0,
    out: Union[None, str, "os.PathLike[str]"] = None,
    render: bool = False,
    progress: bool = True,
    drift: bool = False,
    layout: Union[None, str, "os.PathLike[str]", Any] = None,
    time_limit: Optional[float] = None,
) -> Dict[str, Any]:
    """Runs the mission in the world whose open bay is ``open`` and returns its summary.

    Args:
        open: the world, by its open bay (``layout.worlds``).
        backend: ``"rust"`` (the Rust simulator) or ``"mujoco"`` (``delkit.mujoco``).
        seed: the world's noise seed; a run is deterministic given it.
        out: a directory for ``run.jsonl``, ``summary.json``, ``policy.dot`` and the figures
            (and the film with ``render``); None writes nothing.
        render: record ``out/pass_through_<open>.mp4`` (MuJoCo backend only).
        progress: a ``tqdm.auto`` bar over simulated time, with the last event.
        drift: the report's drifted carrier (Section 8).
        layout: a ``Layout``, a layout file, or None for the report's floor.
        time_limit: simulated seconds after which the mission ends unreached (default 600).

    Returns:
        The ``summary.json`` fields: ``reached_goal``, ``crossed_bay``, ``route_m``, ``sim_s``,
        ``wall_s``, ``disagreements``, ``contradictions``, ``reason``, and the rest of the
        summary (``leaf``, ``safe_by``, ``scouts_read``, ``table``, ``routes`` …).

    Raises:
        ValueError: an unknown backend, or ``render`` without ``backend="mujoco"`` and ``out``.
        delkit.LayoutError: a layout file that does not check, or a world it does not have.
    """
    if backend not in BACKENDS:
        raise ValueError(f"backend: {backend!r} is not one of {', '.join(map(repr, BACKENDS))}")
    if render and backend != "mujoco":
        raise ValueError("render: the film is rendered by MuJoCo; pass backend='mujoco'")
    if render and out is None:
        raise ValueError("render: the film needs a directory to be written to; pass out=")
    started = time.perf_counter()
    layout = _layout(layout)
    world = make_world(layout, open, backend, seed=seed, drift=drift)
    mission = Mission(layout, drift=drift, time_limit=time_limit, seed=seed)
    recorder = None
    if render:
        from delkit.mujoco.film import Recorder

        Path(out).mkdir(parents=True, exist_ok=True)
        recorder = Recorder(world, mission, Path(out) / f"pass_through_{open}.mp4")
    limit = _DEFAULT_TIME_LIMIT if time_limit is None else float(time_limit)
    bar = _progress_bar(progress, limit, f"{open} ({backend})")
    try:
        observations = world.observe()
        shown, last_time, stalled = 0.0, float(world.time), 0
        while True:
            commands = mission.step(observations)
            events = mission.take_events()
            if recorder is not None:
                recorder.capture(events)
            if bar is not None:
                now = min(float(world.time), limit)
                bar.update(round(now - shown, 2))
                shown = now
                if events:
                    bar.set_postfix_str(events[-1]["message"][:60], refresh=False)
            if mission.finished:
                break
            try:
                observations = world.step(commands)
            except Exception as error:  # noqa: BLE001 - the world's failure ends the run
                # As pass-through's run_world: a world that fails a step ends the mission
                # unreached, with the world's error as the reason.
                mission.stop(f"the world failed a step: {type(error).__name__}: {error}")
                continue
            stalled = stalled + 1 if float(world.time) <= last_time else 0
            last_time = float(world.time)
            if stalled > _STALLED_STEPS:
                mission.stop(
                    f"the {backend} world's clock stood at {last_time} s for "
                    f"{_STALLED_STEPS} steps"
                )
    finally:
        if bar is not None:
            bar.close()
        if recorder is not None:
            recorder.close()
    wall_s = time.perf_counter() - started
    if out is not None:
        return mission.write_outputs(out, wall_s, open=open, seed=seed)
    return mission.summary(wall_s, open=open, seed=seed)
