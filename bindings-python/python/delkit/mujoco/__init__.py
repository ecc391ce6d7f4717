"""delkit.mujoco: the pass-through mission's world in MuJoCo (issue 13).

:func:`build_mjcf` generates the MJCF scene of one world from the layout's scene description
(``Layout.scene(world)``); :func:`check_scene` is the scene check of Section 9 (every placed
geom, sliced at laser height, on the box the floor plan draws for it); :class:`MujocoWorld` is
the world interface (``step``, ``time``, ``robots``, ``true_pose``) over it, so that
``delkit.warehouse.run(backend="mujoco")`` drives the unchanged Rust executor; the film
(:mod:`delkit.mujoco.film`) records a run. Needs the ``mujoco`` package
(``pip install 'delkit[mujoco]'``).

The names are imported on first use, not with the package: importing ``mujoco`` reads
``MUJOCO_GL`` and fails on a bad value, and :mod:`delkit.mujoco.gl` exists to say what is
wrong with it before that happens.
"""

from __future__ import annotations

import importlib
from typing import Any

from delkit.mujoco import gl as _gl

# MuJoCo binds its OpenGL backend to MUJOCO_GL when it is first imported, and any module here
# may be the first to import it: so the headless backend (EGL, else OSMesa) is chosen now,
# with ctypes only, unless the user chose one (see delkit.mujoco.gl).
_gl.select_backend()

_EXPORTS = {
    "MujocoWorld": "delkit.mujoco.world",
    "SceneError": "delkit.mujoco.check",
    "build_mjcf": "delkit.mujoco.scene",
    "check_scene": "delkit.mujoco.check",
    "scene_deviation": "delkit.mujoco.check",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'delkit.mujoco' has no attribute {name!r}")
    try:
        value = getattr(importlib.import_module(module), name)
    except ImportError as e:
        if e.name == "mujoco":
            raise ImportError(
                "delkit.mujoco needs the mujoco package (>= 3.2): pip install 'delkit[mujoco]'"
            ) from e
        raise
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
