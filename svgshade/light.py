"""Lights, in the drawing's root user units (y down), as section 4.1 of the paper.

For a canvas point P a light gives two things:

* ``d``, the unit direction the light travels across the canvas (from the light
  toward P, projected on the canvas). The far neighbour of a chord lies along
  ``+d`` from P, the near neighbour along ``-d``.
* ``theta``, the inclination: 0 when the light faces P (no shade), pi/2 when it
  grazes the canvas (shade up to the chord middle), more than pi/2 for a light
  behind the drawing.

Both are evaluated for many points at once: ``points`` is an ``(n, 2)`` array,
``d`` comes back ``(n, 2)`` and ``theta`` ``(n,)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import InputError

#: Key lights a shade may take (the command line's repeated --sun and --light, a job's
#: ``lights:``): each one shades every form of every frame again.
MAX_KEY_LIGHTS = 8


def _finite(name: str, *values: float) -> None:
    for v in values:
        if not math.isfinite(v):
            raise InputError(f"{name} must be finite numbers, got {values}")


@dataclass(frozen=True)
class PointLight:
    """A point light at (x, y, z): x, y in root user units, z > 0 in front of the drawing."""

    x: float
    y: float
    z: float

    def __post_init__(self) -> None:
        _finite("a point light's x, y, z", self.x, self.y, self.z)

    def at(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Travel direction ``d`` (n, 2) and inclination ``theta`` (n,) at ``points`` (n, 2).

        Where the light stands right above a point (|v| = 0) there is no
        azimuth: ``d`` is (0, 0) there and ``theta`` is 0 (or pi when behind).
        """
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        v = np.array([self.x, self.y]) - points  # from P toward the light
        dist = np.hypot(v[:, 0], v[:, 1])
        theta = np.arctan2(dist, self.z)
        with np.errstate(invalid="ignore", divide="ignore"):
            d = np.where(dist[:, None] > 0, -v / dist[:, None], 0.0)
        return d, theta

    def describe(self) -> str:
        return f"point light at ({self.x:g}, {self.y:g}, {self.z:g})"


@dataclass(frozen=True)
class Sun:
    """A directional light, in degrees.

    ``azimuth`` 0 is light from the right (+x), 90 from the top of the screen,
    180 from the left, 270 from below. ``elevation`` 90 faces the drawing
    (no shade), 0 grazes it, negative values light it from behind.
    """

    azimuth: float
    elevation: float

    def __post_init__(self) -> None:
        _finite("a sun's azimuth and elevation", self.azimuth, self.elevation)
        if not -90.0 <= self.elevation <= 90.0:
            raise InputError(f"a sun's elevation must be within -90..90 degrees, got {self.elevation:g}")

    @property
    def direction(self) -> np.ndarray:
        """The travel direction ``d`` (2,): away from the light, in y-down coordinates."""
        a = math.radians(self.azimuth)
        # Toward the light is (cos a, -sin a) on a y-down canvas; light travels the other way.
        return np.array([-math.cos(a), math.sin(a)])

    @property
    def theta(self) -> float:
        """The inclination in radians, the same at every point."""
        return math.radians(90.0 - self.elevation)

    def at(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = np.asarray(points).reshape(-1, 2).shape[0]
        return np.broadcast_to(self.direction, (n, 2)).copy(), np.full(n, self.theta)

    def describe(self) -> str:
        return f"sun at azimuth {self.azimuth:g}, elevation {self.elevation:g}"


Light = PointLight | Sun


def light_spec(light: Light, number: Callable[[float], float] = float) -> dict[str, object]:
    """``light`` as a job file gives it: ``{"sun": {"azimuth": A, "elevation": E}}`` (degrees)
    or ``{"point": [x, y, z]}`` (root user units), each number passed through ``number``.
    Jobs, sweep.json and the studio's messages all say a light so."""
    if isinstance(light, Sun):
        return {"sun": {"azimuth": number(light.azimuth), "elevation": number(light.elevation)}}
    return {"point": [number(light.x), number(light.y), number(light.z)]}


def light_of_spec(spec: dict[str, Any]) -> Light:
    """The light a :func:`light_spec` mapping gives (``KeyError``, ``TypeError`` or
    ``ValueError`` when it is not one; :class:`InputError` for a sun out of range)."""
    if "sun" in spec:
        return Sun(float(spec["sun"]["azimuth"]), float(spec["sun"]["elevation"]))
    x, y, z = (float(v) for v in spec["point"])
    return PointLight(x, y, z)
