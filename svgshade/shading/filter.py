"""The light bilateral filter of section 4.2.3, on the shade points.

Points are ``(n, 2)`` arrays in user units; distances in the weights are in the
area's pixels, so the filter is scale invariant.
"""

from __future__ import annotations

import numpy as np

SIGMA_1 = 11.0  # bilateral filter, in area pixels (section 4.2.3)
SIGMA_2 = 7.0  # bilateral filter, in point indices
ETA = 2  # half window of the filter
TAUBIN_LAMBDA = 0.5  # Eq. 2's mean applied as lambda|mu smoothing (see bilateral_filter_lines)
TAUBIN_MU = -0.53
TAUBIN_PASSES = 2


def _weighted_mean(points: np.ndarray, pixel: float, apart: list[np.ndarray], ends: np.ndarray) -> np.ndarray:
    """Eq. 2 read as paper-notes.md does: a normalised weighted mean over k = i-eta..i+eta,
    ``w(i,k) = exp(-||S(i)-S(k)|| / sigma_1^2 - |i-k| / sigma_2^2)``, distances in area
    pixels (so the filter is scale invariant); end points kept.

    ``points`` (n, 2) may be several lines end to end: ``apart[o]`` (n,) says where the
    neighbour at offset ``o - eta`` is in another line (or past the ends), where it weighs
    nothing, and ``ends`` (n,) where a line ends. One offset at a time, on shifted views:
    a relight filters every shade line four times, and this is on the studio's live path."""
    n = len(points)
    padded = np.concatenate([np.repeat(points[:1], ETA, axis=0), points, np.repeat(points[-1:], ETA, axis=0)])
    total = np.zeros_like(points)
    weight = np.zeros(n)
    for offset in range(-ETA, ETA + 1):
        neighbours = padded[ETA + offset : ETA + offset + n]
        dist = np.hypot(neighbours[:, 0] - points[:, 0], neighbours[:, 1] - points[:, 1]) / pixel
        w = np.exp(-dist / SIGMA_1**2 - abs(offset) / SIGMA_2**2)
        w[apart[offset + ETA]] = 0.0
        total += w[:, None] * neighbours
        weight += w
    out = total / weight[:, None]
    out[ends] = points[ends]
    return out


def bilateral_filter_lines(lines: list[np.ndarray], pixel: float) -> list[np.ndarray]:
    """The light bilateral filter of section 4.2.3 on each shade line (n_j, 2), ends kept.
    The lines are independent; they are filtered in one pass, for a quarter of the calls
    when an area has several (the numbers are the same as one line at a time).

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
    taken = [i for i, points in enumerate(lines) if len(points) >= 3]
    out = [points.copy() for points in lines]
    if not taken:
        return out
    lengths = np.array([len(lines[i]) for i in taken])
    starts = np.concatenate([[0], np.cumsum(lengths)[:-1]])
    joined = np.concatenate([lines[i] for i in taken]).astype(float)
    which = np.repeat(np.arange(len(lengths)), lengths)
    position, length = np.arange(len(joined)) - starts[which], lengths[which]
    apart = [(position + o < 0) | (position + o >= length) for o in range(-ETA, ETA + 1)]
    ends = (position == 0) | (position == length - 1)
    for _ in range(TAUBIN_PASSES):
        joined = joined + TAUBIN_LAMBDA * (_weighted_mean(joined, pixel, apart, ends) - joined)
        joined = joined + TAUBIN_MU * (_weighted_mean(joined, pixel, apart, ends) - joined)
    for i, start, length in zip(taken, starts, lengths, strict=True):
        out[i] = joined[start : start + length]
    return out
