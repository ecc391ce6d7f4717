"""The film's two views: a top view of the whole hall and a chase view behind one robot.

Both are MuJoCo free cameras (``mujoco.MjvCamera``) set from the layout's geometry and the
robots' true poses, so the scene needs no camera of its own. :func:`project` maps floor points
to pixels through the camera MuJoCo actually rendered with (the ``MjvGLCamera`` of the scene),
so that labels drawn over a frame sit on what they name.
"""

from __future__ import annotations

import math
from typing import Sequence, Tuple

import numpy as np

__all__ = ["top_camera", "ChaseCamera", "project"]


def top_camera(
    hall_min: Sequence[float], hall_max: Sequence[float], aspect: float, fovy_deg: float
) -> "object":
    """A camera straight above the hall's centre that fits the hall to a frame of ``aspect``.

    The hall's longer side runs across the frame. For the report's hall (30 × 50 m, the lane
    along y) north (+y) is to the right and west (−x) at the top. ``fovy_deg`` is the model's
    vertical field of view (``model.vis.global_.fovy``), which MuJoCo's free camera uses.
    """
    import mujoco

    span_x = float(hall_max[0]) - float(hall_min[0])
    span_y = float(hall_max[1]) - float(hall_min[1])
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.lookat[:] = [
        (float(hall_min[0]) + float(hall_max[0])) / 2,
        (float(hall_min[1]) + float(hall_max[1])) / 2,
        0.0,
    ]
    # The image's up direction is the horizontal direction the azimuth names: -x (west up,
    # north right) when the hall is longer along y, +y (north up) otherwise.
    if span_y >= span_x:
        camera.azimuth, across, down = 180.0, span_y, span_x
    else:
        camera.azimuth, across, down = 90.0, span_x, span_y
    camera.elevation = -89.9
    half_fov = math.radians(fovy_deg) / 2
    needed = max(down, across / aspect) * 1.04  # a margin of 2 % each side
    camera.distance = needed / 2 / math.tan(half_fov)
    return camera


class ChaseCamera:
    """A free camera behind and above one robot, turning with it smoothly.

    The azimuth follows the robot's heading through a first-order filter of time constant
    ``lag_s`` (so a robot turning on the spot swings the view rather than snapping it), and a
    change of robot moves the view at once.
    """

    def __init__(self, distance: float = 3.5, elevation: float = -35.0, lag_s: float = 1.0):
        import mujoco

        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.camera.distance = distance
        self.camera.elevation = elevation
        self.lag_s = lag_s
        self._robot = None
        self._azimuth = 0.0

    def follow(self, robot: str, pose: Tuple[float, float, float], dt: float) -> "object":
        """Aim at ``robot`` at ``pose`` (x, y, yaw), ``dt`` seconds after the last call."""
        x, y, yaw = pose
        heading = math.degrees(yaw)
        if robot != self._robot:
            self._robot, self._azimuth = robot, heading
        else:
            turn = (heading - self._azimuth + 180.0) % 360.0 - 180.0
            self._azimuth += turn * (1.0 - math.exp(-max(dt, 0.0) / self.lag_s))
        self.camera.lookat[:] = [x, y, 0.35]
        self.camera.azimuth = self._azimuth
        return self.camera


def project(gl_camera: "object", points: np.ndarray, width: int, height: int) -> np.ndarray:
    """Pixel coordinates (u right, v down) of world ``points`` (n × 3) in a rendered frame.

    ``gl_camera`` is ``renderer.scene.camera[0]`` after ``update_scene``: MuJoCo draws with the
    frustum it holds (left/right at ``center ∓ width``, ``bottom``/``top`` at the near plane).
    Points behind the camera get NaN.
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    forward = np.asarray(gl_camera.forward, dtype=np.float64)
    up = np.asarray(gl_camera.up, dtype=np.float64)
    right = np.cross(forward, up)
    rel = points - np.asarray(gl_camera.pos, dtype=np.float64)
    xc, yc, zc = rel @ right, rel @ up, rel @ forward
    bottom, top = float(gl_camera.frustum_bottom), float(gl_camera.frustum_top)
    half_width = float(gl_camera.frustum_width)
    if half_width <= 0.0:
        # MuJoCo leaves the width to the viewport's aspect ratio.
        half_width = (top - bottom) / 2 * width / height
    centre = float(gl_camera.frustum_center)
    if gl_camera.orthographic:
        xn, yn = xc, yc
    else:
        with np.errstate(divide="ignore", invalid="ignore"):
            scale = np.where(zc > 1e-9, float(gl_camera.frustum_near) / zc, np.nan)
        xn, yn = xc * scale, yc * scale
    u = (xn - (centre - half_width)) / (2 * half_width) * width
    v = (top - yn) / (top - bottom) * height
    return np.stack([u, v], axis=1)
