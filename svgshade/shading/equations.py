"""The paper's shade equations of section 4.2, each written once (``paper-notes.md``'s reading).

A chord of the area along the light's travel runs from its near end ``N_n`` (toward the light)
to its far end ``N_f``. Eq. 1 places the shade line's point ``S`` on it a share
``k = (1 - cos theta) / 2`` of its length from the far end; the shade lies between ``S`` and
``N_f``. Eq. 3, for a concave shade, measures the same share from the near end. On a sphere
``k`` is exactly the part of the slice along the light where ``n . l < 0``, which is why the
surface construction gives Eq. 1's crescent on a disc.

Every function takes floats or numpy arrays alike (arithmetic only, or ``np`` on arrays), so
the walk's per-chord floats and the sweep's arrays share one formula. Eq. 2 (the filter) is
:mod:`svgshade.shading.filter`, Eq. 4 :func:`svgshade.shading.engine.concave_accentuation`,
Eq. 5 :mod:`svgshade.shading.shadow` and Eqs. 6-8 :mod:`svgshade.animation.propagate`.
"""

from __future__ import annotations

import math
from typing import TypeVar, overload

import numpy as np

Value = TypeVar("Value", float, np.ndarray)


@overload
def shaded_share(theta: float) -> float: ...
@overload
def shaded_share(theta: np.ndarray) -> np.ndarray: ...
def shaded_share(theta: float | np.ndarray) -> float | np.ndarray:
    """Eq. 1's ``k = (1 - cos theta) / 2``: the share of a chord in shade, for the light's
    inclination ``theta`` (radians: 0 faces the drawing, pi/2 lies in its plane)."""
    if isinstance(theta, np.ndarray):
        return (1.0 - np.cos(theta)) / 2.0
    return (1.0 - math.cos(theta)) / 2.0


@overload
def point_light_inclination(distance: float, height: float) -> float: ...
@overload
def point_light_inclination(distance: np.ndarray, height: float) -> np.ndarray: ...
def point_light_inclination(distance: float | np.ndarray, height: float) -> float | np.ndarray:
    """A point light's inclination ``theta = atan2(|v|, Z)`` at a canvas point ``distance``
    from the light's foot, the light ``height`` above the drawing (``paper-notes.md``: the
    inclination is taken at the canvas point; for a chord, at its middle)."""
    if isinstance(distance, np.ndarray):
        return np.arctan2(distance, height)
    return math.atan2(distance, height)


def shade_point(near: Value, far: Value, share: Value | float, concave: bool) -> Value:
    """``S`` on the chord from ``near`` to ``far`` (positions along it, or one coordinate of
    its ends): Eq. 1, ``share`` of the chord from the far end; Eq. 3 (``concave``), from the
    near end."""
    if concave:
        return near + share * (far - near)  # Eq. 3
    return far + share * (near - far)  # Eq. 1
