"""The scene check of Section 9: every placed geom, sliced at laser height with its transform
applied, must lie on the box the floor plan draws for it, to within one cell.

This is the check that refuses the report's ShelfD defect (Section 11): a footprint table
that permuted a shelf's axes stood every unit a quarter turn from its plan, and the lasers saw
between the columns. Here each static geom of a compiled model is cut by the scan plane with
its world transform (body and geom frames composed by MuJoCo's kinematics, a mesh's scale
applied by its compiler), and the extent of the cut is compared with the plan's box of the
same name (the names :func:`delkit.mujoco.scene.placed_boxes` gives). A geom refused is named
with both extents and the side that is off, e.g. a quarter-turned rack:

    rack_00 ('block row 1, west wall-t1'): sliced at z = 0.180 m it spans x [-13.810, -12.930]
    y [-6.190, -2.930], the plan draws x [-15.000, -11.740] y [-5.000, -4.120]: 1.190 m off,
    more than 0.100 m (west side 1.190 m, east side 1.190 m, south side 1.190 m, ...)

Cuts are exact for boxes and meshes (the plane through the triangles); other primitives are
cut as their bounding box (a conservative extent). Geoms in no plan box are refused when the
lidar or a robot could meet them at laser height; geoms that end below the plane (the floor's
markings, the dock) are not solids of the plan and are not cut.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any, Mapping, Optional

import mujoco
import numpy as np

from delkit.mujoco.scene import LIDAR_GROUPS, Box, laser_height, placed_boxes


class SceneError(ValueError):
    """A scene whose geoms do not stand where the floor plan draws them (Section 9)."""

    def __init__(self, problems: list[str]) -> None:
        self.problems = list(problems)
        head = f"the scene fails its check against the floor plan ({len(problems)} geoms):"
        super().__init__("\n  ".join([head, *problems]))


@dataclass(frozen=True)
class Slice:
    """One geom cut by the scan plane: its extent there and the plan's box for it."""

    geom: str
    plan: Optional[Box]
    min_x: float
    min_y: float
    max_x: float
    max_y: float

    def extent(self) -> str:
        return (
            f"x [{self.min_x:.3f}, {self.max_x:.3f}] y [{self.min_y:.3f}, {self.max_y:.3f}]"
        )

    def sides(self) -> dict[str, float]:
        """How far each side of the cut lies from the plan's (metres, >= 0)."""
        p = self.plan
        assert p is not None
        return {
            "west": abs(self.min_x - p.min_x),
            "east": abs(self.max_x - p.max_x),
            "south": abs(self.min_y - p.min_y),
            "north": abs(self.max_y - p.max_y),
        }

    def deviation(self) -> float:
        """The largest distance of a side of the cut from the plan's, metres."""
        return max(self.sides().values())


_BOX_CORNERS = np.array(list(itertools.product((-1.0, 1.0), repeat=3)))
_BOX_EDGES = [
    (i, j)
    for i, j in itertools.combinations(range(8), 2)
    if np.sum(_BOX_CORNERS[i] != _BOX_CORNERS[j]) == 1
]


def _cut_edges(points: np.ndarray, edges: np.ndarray, z: float) -> Optional[np.ndarray]:
    """The points where the segments ``points[edges]`` cross the plane at height ``z`` (and
    the vertices lying on it), or None where nothing reaches the plane."""
    a, b = points[edges[:, 0]], points[edges[:, 1]]
    da, db = a[:, 2] - z, b[:, 2] - z
    crossing = (da * db < 0.0)
    t = da[crossing] / (da[crossing] - db[crossing])
    cut = a[crossing] + t[:, None] * (b[crossing] - a[crossing])
    on = points[np.abs(points[:, 2] - z) < 1e-12]
    pts = np.concatenate([cut, on]) if len(on) else cut
    return pts if len(pts) else None


def _geom_points(model: mujoco.MjModel, data: mujoco.MjData, g: int):
    """The geom's vertices in the world and the edges joining them."""
    pos = data.geom_xpos[g]
    mat = data.geom_xmat[g].reshape(3, 3)
    if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH:
        mesh = model.geom_dataid[g]
        v0, nv = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
        f0, nf = model.mesh_faceadr[mesh], model.mesh_facenum[mesh]
        verts = model.mesh_vert[v0 : v0 + nv]
        faces = model.mesh_face[f0 : f0 + nf]
        edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
        return verts @ mat.T + pos, edges
    if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
        centre, half = np.zeros(3), model.geom_size[g]
    else:
        # Other primitives: their bounding box in the geom's frame.
        centre, half = model.geom_aabb[g][:3], model.geom_aabb[g][3:]
    corners = centre + _BOX_CORNERS * half
    return corners @ mat.T + pos, np.array(_BOX_EDGES)


def _static(model: mujoco.MjModel, g: int) -> bool:
    """Whether the geom is fixed to the world (no joint between it and the world body)."""
    body = model.geom_bodyid[g]
    while body != 0:
        if model.body_jntnum[body] > 0:
            return False
        body = model.body_parentid[body]
    return True


def _meets_something(model: mujoco.MjModel, g: int) -> bool:
    """Whether a robot or a lidar could meet the geom: it collides, or the lidar's rays see
    it (a visible geom of a lidar group)."""
    collides = model.geom_contype[g] != 0 or model.geom_conaffinity[g] != 0
    seen = model.geom_group[g] in LIDAR_GROUPS and model.geom_rgba[g][3] > 0
    return bool(collides or seen)


def slices(model: mujoco.MjModel, scene: Mapping[str, Any]) -> tuple[list[Slice], list[str]]:
    """Every static geom that reaches the scan plane, cut there, with the plan's box for it;
    and the plan's boxes no geom stands for."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    z = laser_height(scene)
    plan = dict(placed_boxes(scene))
    found: list[Slice] = []
    seen: set[str] = set()
    for g in range(model.ngeom):
        if not _static(model, g) or model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE:
            continue
        name = model.geom(g).name or f"geom {g}"
        points, edges = _geom_points(model, data, g)
        cut = _cut_edges(points, edges, z)
        if cut is None:
            if name in plan:
                seen.add(name)
                found.append(Slice(name, plan[name], np.nan, np.nan, np.nan, np.nan))
            continue
        if name not in plan and not _meets_something(model, g):
            continue
        seen.add(name)
        lo, hi = cut[:, :2].min(axis=0), cut[:, :2].max(axis=0)
        found.append(Slice(name, plan.get(name), lo[0], lo[1], hi[0], hi[1]))
    missing = [name for name in plan if name not in seen]
    return found, missing


def check_scene(
    model: mujoco.MjModel, scene: Mapping[str, Any], tolerance: Optional[float] = None
) -> list[str]:
    """The geoms of ``model`` that do not stand where ``scene``'s floor plan draws them, one
    message each (empty when the scene is clean).

    Each static geom reaching the scan plane (``scene["lidar"]["height"]``) is cut there with
    its world transform; every side of the cut must lie within ``tolerance`` (default: one
    cell, ``scene["grid"]["resolution"]``) of the same side of the plan's box for it. A plan
    box with no geom, a geom of the plan that does not reach the plane, and a geom a robot or a
    lidar could meet that is in no plan box are refused too.
    """
    tol = float(scene["grid"]["resolution"]) if tolerance is None else float(tolerance)
    z = laser_height(scene)
    found, missing = slices(model, scene)
    problems = []
    for s in found:
        if s.plan is None:
            problems.append(
                f"{s.geom}: sliced at z = {z:.3f} m it spans {s.extent()}, and the floor plan "
                "draws no box for it"
            )
            continue
        if np.isnan(s.min_x):
            problems.append(
                f"{s.geom} ({s.plan.name!r}): does not reach the scan plane at z = {z:.3f} m; "
                f"the plan draws {s.plan.extent()}"
            )
            continue
        sides = s.sides()
        if max(sides.values()) > tol:
            off = ", ".join(f"{k} side {v:.3f} m" for k, v in sides.items() if v > tol)
            problems.append(
                f"{s.geom} ({s.plan.name!r}): sliced at z = {z:.3f} m it spans {s.extent()}, "
                f"the plan draws {s.plan.extent()}: {s.deviation():.3f} m off, more than "
                f"{tol:.3f} m ({off})"
            )
    for name in missing:
        problems.append(f"{name}: the plan draws a box the scene has no geom for")
    return problems


def scene_deviation(model: mujoco.MjModel, scene: Mapping[str, Any]) -> tuple[int, float]:
    """How many geoms were cut and the largest distance of a side of a cut from its plan box
    (the report: 73 placed models agree to 0.015 m)."""
    found, _ = slices(model, scene)
    sized = [s for s in found if s.plan is not None and not np.isnan(s.min_x)]
    return len(sized), max((s.deviation() for s in sized), default=0.0)
