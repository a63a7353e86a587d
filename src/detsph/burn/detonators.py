"""Distances from the detonators of programmed burn (docs/method.md §3).

A detonator (``detsph.problem.Detonator``) is a ``plane`` (through ``point`` with unit
``normal``), a ``line`` (the segment ``point`` to ``end``, a line detonator seen in the 2D
section) or a ``point``.  ``signed_distance`` works on coordinate arrays of any shape (the
particles, or the nodes of the fast-marching grid of ``burn.huygens``).
"""

from __future__ import annotations

import numpy as np

from ..problem import Detonator


def signed_distance(X: np.ndarray, Y: np.ndarray, det: Detonator) -> np.ndarray:
    """Distance of the points (X, Y) from a point or segment detonator; the signed distance
    (x - point) . normal for a plane (negative behind it)."""
    px, py = det.point
    if det.type == "plane":
        return (X - px) * det.normal[0] + (Y - py) * det.normal[1]
    if det.type == "point":
        return np.hypot(X - px, Y - py)
    bx, by = det.end
    ex, ey = bx - px, by - py
    s = np.clip(((X - px) * ex + (Y - py) * ey) / max(ex * ex + ey * ey, 1e-300), 0.0, 1.0)
    return np.hypot(X - (px + s * ex), Y - (py + s * ey))


def distance(x: np.ndarray, det: Detonator) -> np.ndarray:
    """Straight-line run distance L from a detonator to the points x (N, 2), mm: a plane
    lights everything behind it at once (L = 0 there)."""
    d = signed_distance(x[:, 0], x[:, 1], det)
    return np.maximum(d, 0.0) if det.type == "plane" else d
