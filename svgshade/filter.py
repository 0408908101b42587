"""The light bilateral filter of section 4.2.3, on the shade points.

Points are ``(n, 2)`` arrays in user units; distances in the weights are in the
area's pixels, so the filter is scale invariant.
"""

from __future__ import annotations

import numpy as np

SIGMA_1 = 11.0  # bilateral filter, in area pixels (section 4.2.3)
SIGMA_2 = 7.0  # bilateral filter, in point indices
ETA = 2  # half window of the filter
TAUBIN_LAMBDA = 0.5  # Eq. 2's mean applied as lambda|mu smoothing (see bilateral_filter)
TAUBIN_MU = -0.53
TAUBIN_PASSES = 2


def _weighted_mean(points: np.ndarray, pixel: float) -> np.ndarray:
    """Eq. 2 read as paper-notes.md does: a normalised weighted mean over k = i-eta..i+eta,
    ``w(i,k) = exp(-||S(i)-S(k)|| / sigma_1^2 - |i-k| / sigma_2^2)``, distances in area
    pixels (so the filter is scale invariant); end points kept."""
    n = len(points)
    offsets = np.arange(-ETA, ETA + 1)
    idx = np.arange(n)[:, None] + offsets[None, :]
    valid = (idx >= 0) & (idx < n)
    idx = np.clip(idx, 0, n - 1)
    neighbours = points[idx]  # (n, 2 eta + 1, 2)
    dist = np.hypot(*(neighbours - points[:, None, :]).transpose(2, 0, 1)) / pixel
    w = np.exp(-dist / SIGMA_1**2 - np.abs(offsets)[None, :] / SIGMA_2**2) * valid
    out = (w[:, :, None] * neighbours).sum(axis=1) / w.sum(axis=1)[:, None]
    out[0], out[-1] = points[0], points[-1]
    return out


def bilateral_filter(points: np.ndarray, pixel: float) -> np.ndarray:
    """The light bilateral filter of section 4.2.3 on the shade points (n, 2), ends kept.

    Eq. 2's weighted mean F is applied as Taubin's lambda|mu smoothing
    (lambda = :data:`TAUBIN_LAMBDA`, mu = :data:`TAUBIN_MU`, :data:`TAUBIN_PASSES`
    passes): ``S += lambda (F(S) - S)`` then ``S += mu (F(S) - S)``.

    Why not F itself: a weighted mean pulls every point toward its centre of
    curvature by about s^2 / rho (s the spacing, rho the radius of
    curvature); at the paper's spacing of a tenth of the width a disc's shade
    comes out 10-15% larger than Eq. 1 says. Tukey's twicing still leaves
    2-4% on ellipses. Taubin's pair of steps cancels the shrinkage of smooth
    curves (the shade keeps Eq. 1 within the flattening error) while still
    damping point jitter, the "small discontinuities" the filter is for.
    """
    out = points.copy()
    if len(points) < 3:
        return out
    for _ in range(TAUBIN_PASSES):
        out = out + TAUBIN_LAMBDA * (_weighted_mean(out, pixel) - out)
        out = out + TAUBIN_MU * (_weighted_mean(out, pixel) - out)
    return out
