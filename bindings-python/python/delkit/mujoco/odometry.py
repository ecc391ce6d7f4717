"""Wheel odometry from the wheel hinges' encoders, with the Rust simulator's drift model.

The model is that of ``examples/pass-through/src/sim/odometry.rs``: each robot's wheels carry a
scale error fixed for the run, ``s * scale_bias - y * yaw_bias / 2`` (left) and
``s * scale_bias + y * yaw_bias / 2`` (right) with the signs ``s``, ``y`` drawn once from the
robot's own stream; each increment ``d`` a wheel rolls reads ``d * (1 + bias)`` plus Gaussian
noise of ``wheel_sigma * sqrt(|d|)`` (a random walk in distance); the readings are integrated
with the nominal wheel base at the midpoint heading. The one difference is where ``d`` comes
from: here it is what the wheel really turned (its hinge angle times its radius), so a wheel
that slips or stalls is read as it turned, as a real encoder reads it.
"""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np


def wrap_angle(angle: float) -> float:
    """An angle in (-pi, pi]."""
    a = math.fmod(angle, 2.0 * math.pi)
    if a <= -math.pi:
        a += 2.0 * math.pi
    elif a > math.pi:
        a -= 2.0 * math.pi
    return a


class WheelOdometry:
    """One robot's odometry: the pose it believes, its wheels' biases and its noise stream."""

    def __init__(
        self,
        start: tuple[float, float, float],
        wheel_base: float,
        model: Mapping[str, Any],
        rng: np.random.Generator,
    ) -> None:
        self.x, self.y, self.yaw = (float(v) for v in start)
        self.wheel_base = float(wheel_base)
        for key in ("wheel_sigma", "scale_bias", "yaw_bias"):
            v = float(model[key])
            if not (math.isfinite(v) and v >= 0.0):
                raise ValueError(f"odometry {key} = {v} must be finite and >= 0")
        # The same order of draws as the Rust simulator: the scale's sign, then the yaw's.
        scale = float(rng.choice((-1.0, 1.0))) * float(model["scale_bias"])
        yaw = float(rng.choice((-1.0, 1.0))) * float(model["yaw_bias"])
        self.left_bias = scale - 0.5 * yaw
        self.right_bias = scale + 0.5 * yaw
        self.wheel_sigma = float(model["wheel_sigma"])
        self._rng = rng
        # Standard normal draws taken from the stream a block at a time: one numpy call per
        # block instead of one per physics step (the same stream, consumed in order).
        self._normals = np.empty(0)
        self._next = 0

    @property
    def pose(self) -> tuple[float, float, float]:
        """The pose odometry reports, ``(x, y, yaw)``."""
        return (float(self.x), float(self.y), float(self.yaw))

    def yaw_drift_per_metre(self) -> float:
        """The heading drift of this robot's bias, radians per metre driven (signed)."""
        return (self.right_bias - self.left_bias) / self.wheel_base

    def advance(self, left: float, right: float) -> None:
        """Records what the wheels rolled since the last call (metres of tread, signed)."""
        left, right = float(left), float(right)
        if self.wheel_sigma > 0.0:
            if self._next + 2 > len(self._normals):
                self._normals = self._rng.standard_normal(4096).tolist()
                self._next = 0
            n0, n1 = self._normals[self._next], self._normals[self._next + 1]
            self._next += 2
            left = left * (1.0 + self.left_bias) + self.wheel_sigma * math.sqrt(abs(left)) * n0
            right = right * (1.0 + self.right_bias) + self.wheel_sigma * math.sqrt(abs(right)) * n1
        else:
            left *= 1.0 + self.left_bias
            right *= 1.0 + self.right_bias
        distance = 0.5 * (left + right)
        turn = (right - left) / self.wheel_base
        # Midpoint heading: exact for arcs to second order in the turn of one step.
        heading = self.yaw + 0.5 * turn
        self.x += distance * math.cos(heading)
        self.y += distance * math.sin(heading)
        self.yaw = wrap_angle(self.yaw + turn)
