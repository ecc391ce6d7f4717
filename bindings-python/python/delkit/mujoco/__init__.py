"""delkit.mujoco: the pass-through mission's world in MuJoCo (issue 13).

:func:`build_mjcf` generates the MJCF scene of one world from the layout's scene description
(``Layout.scene(world)``); :func:`check_scene` is the scene check of Section 9 (every placed
geom, sliced at laser height, on the box the floor plan draws for it); :class:`MujocoWorld` is
the world interface (``step``, ``time``, ``robots``, ``true_pose``) over it, so that
``delkit.warehouse.run(backend="mujoco")`` drives the unchanged Rust executor. Needs the
``mujoco`` package (``pip install delkit[mujoco]``); nothing here renders.
"""

try:
    import mujoco as _mujoco  # noqa: F401
except ImportError as e:  # pragma: no cover - exercised only without the extra
    raise ImportError(
        "delkit.mujoco needs the mujoco package (>= 3.2): pip install 'delkit[mujoco]'"
    ) from e

from delkit.mujoco.check import SceneError, check_scene, scene_deviation
from delkit.mujoco.scene import build_mjcf
from delkit.mujoco.world import MujocoWorld

__all__ = ["MujocoWorld", "SceneError", "build_mjcf", "check_scene", "scene_deviation"]
