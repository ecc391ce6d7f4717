"""A planar lidar in MuJoCo: one ``mj_multiRay`` call per scan from the robot's lidar site,
with the Rust simulator's range noise and dropout.

Conventions are those of ``sensor_msgs/LaserScan`` (REP 117) and of the Rust simulator's lidar
(``examples/pass-through/src/lidar.rs``): beam ``i`` points ``i * 2 pi / beams`` counter-clockwise
from straight ahead, in the plane of the site; a beam that meets nothing within ``range_max``
reports +inf; each beam is dropped (reported as 0.0, below ``range_min``) with probability
``dropout``, and otherwise a return gets Gaussian noise of ``range_sigma`` (clipped at 0), a
beam with no return staying +inf. The rays see the solids and the other robots' chassis (geom
groups :data:`~delkit.mujoco.scene.LIDAR_GROUPS`), never the robot's own body, the floor or
anything drawn only for films.
"""

from __future__ import annotations

import math
from typing import Any, Mapping

import mujoco
import numpy as np

from delkit.mujoco.scene import LIDAR_GROUPS

# mujoco 4 added a `normal` output to mj_multiRay, between `dist` and `nray`.
_MULTIRAY_HAS_NORMAL = "normal" in (mujoco.mj_multiRay.__doc__ or "").split("->")[0]


class Lidar:
    """One robot's lidar: its beams in the site's frame, its noise and its seeded stream.

    ``rng`` is the robot's own generator (each robot's lidar draws from its own stream, as in
    the Rust simulator, so that one sensor's draws never change another's).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        site: str,
        body: str,
        spec: Mapping[str, Any],
        rng: np.random.Generator,
        *,
        noise: bool = True,
    ) -> None:
        self.site = model.site(site).id
        self.body = model.body(body).id
        self.beams = int(spec["beams"])
        if self.beams < 1:
            raise ValueError(f"lidar.beams = {self.beams}: a scan needs at least one beam")
        self.range_min = float(spec["range_min"])
        self.range_max = float(spec["range_max"])
        if not (0.0 <= self.range_min < self.range_max and math.isfinite(self.range_max)):
            raise ValueError(
                f"lidar: need 0 <= range_min < range_max, got {self.range_min}, {self.range_max}"
            )
        self.range_sigma = float(spec.get("range_sigma", 0.0)) if noise else 0.0
        self.dropout = float(spec.get("dropout", 0.0)) if noise else 0.0
        if not (math.isfinite(self.range_sigma) and self.range_sigma >= 0.0):
            raise ValueError(f"lidar.range_sigma = {self.range_sigma} must be finite and >= 0")
        if not (0.0 <= self.dropout <= 1.0):
            raise ValueError(f"lidar.dropout = {self.dropout} must be a probability")
        self.increment = 2.0 * math.pi / self.beams
        angles = np.arange(self.beams) * self.increment
        # Unit directions in the site's frame (x ahead, y left), one row a beam.
        self._local = np.stack([np.cos(angles), np.sin(angles), np.zeros(self.beams)], axis=1)
        self._groups = np.zeros(6, dtype=np.uint8)
        self._groups[list(LIDAR_GROUPS)] = 1
        self._geomid = np.zeros(self.beams, dtype=np.int32)
        self._dist = np.zeros(self.beams, dtype=np.float64)
        self._rng = rng

    def true_ranges(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """The exact distance along each beam to the first geom it meets (+inf beyond
        ``range_max``), from the site's pose in ``data`` (kinematics must be current)."""
        origin = data.site_xpos[self.site]
        frame = data.site_xmat[self.site].reshape(3, 3)
        vec = np.ascontiguousarray((self._local @ frame.T).ravel())
        args = [model, data, origin, vec, self._groups, 1, self.body, self._geomid, self._dist]
        if _MULTIRAY_HAS_NORMAL:
            args.append(None)
        mujoco.mj_multiRay(*args, self.beams, self.range_max)
        d = self._dist
        return np.where((d >= 0.0) & (d <= self.range_max), d, np.inf)

    def scan(self, model: mujoco.MjModel, data: mujoco.MjData) -> dict:
        """A scan as the observation dict carries it: the true ranges, each dropped with the
        dropout probability or else perturbed by Gaussian noise, as float32."""
        ranges = self.true_ranges(model, data)
        dropped = self._rng.random(self.beams) < self.dropout if self.dropout > 0 else None
        if self.range_sigma > 0:
            noisy = np.maximum(ranges + self._rng.normal(0.0, self.range_sigma, self.beams), 0.0)
            ranges = np.where(np.isfinite(ranges), noisy, np.inf)
        if dropped is not None:
            ranges = np.where(dropped, 0.0, ranges)
        return {
            "angle_min": 0.0,
            "angle_increment": self.increment,
            "range_min": self.range_min,
            "range_max": self.range_max,
            "ranges": ranges.astype(np.float32),
        }
