"""Lighting times of programmed burn (docs/method.md §3), by the deck's method.

Every explosive particle with a detonation speed D > 0 gets t_l = min over the detonators of
t_det + T, with T the travel time of the detonation front:
- ``straight``: T = L / D with L the straight-line distance (``burn.detonators.distance``),
  exact only with line of sight inside one explosive;
- ``huygens`` (the default): the first arrival of a front that runs only inside the
  explosives, around inert inclusions and across explosives of different D, by fast marching
  (``burn.huygens``).
Inert particles (D = 0), and explosive that no path reaches, get +inf.  The SPH
(``solver.simulation``) and the 1D grid code (``reference.lagrange1d``) both call
:func:`lighting_times`.
"""

from __future__ import annotations

import numpy as np

from ..problem import Detonator, LightingSpec
from . import huygens
from .detonators import distance


def straight_times(x: np.ndarray, speed: np.ndarray, detonators: list[Detonator]) -> np.ndarray:
    """t_l = min over detonators of t_det + L / D for particles with D > 0; +inf for inert
    particles (speed 0) and when there is no detonator."""
    t = np.full(x.shape[0], np.inf)
    he = speed > 0
    for det in detonators:
        t[he] = np.minimum(t[he], det.time + distance(x[he], det) / speed[he])
    return t


def lighting_times(lighting: LightingSpec, x: np.ndarray, speed: np.ndarray,
                   detonators: list[Detonator], *, spacing, dx: float, box,
                   periodic=(False, False)) -> np.ndarray:
    """Lighting times of the points x (N, 2) with detonation speeds ``speed`` (0: inert) by
    ``lighting.method``; ``spacing``: each point's lattice spacing, ``dx`` the domain's,
    ``box`` = ((x0, x1), (y0, y1)) the domain, ``periodic`` its periodic axes."""
    if lighting.method == "straight":
        return straight_times(x, speed, detonators)
    return huygens.lighting_times(x, speed, detonators, spacing=spacing, dx=dx, box=box,
                                  refine=lighting.refine, periodic=periodic)
