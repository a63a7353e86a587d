"""Huygens lighting times for programmed burn by fast marching (docs/method.md §3).

The lighting time of an explosive particle is t_l = min over detonators of t_det + T(x), with T
the first-arrival time of the detonation front that runs only inside the explosive(s): the
solution of the eikonal equation |grad T| = 1/D(x) with T = 0 on the detonator.  Around inert
inclusions the front bends and leaves shadows; where the wave crosses from one explosive into
another, each uses its own D along the path (T = integral ds / D).  The straight-line times of
``lighting.straight_times`` are the special case of line of sight in one explosive.

Method (computed once, before the run; numpy and scikit-fmm):

1. Grid: nodes at the cell centres of a lattice of spacing g = dx / refine laid over the domain
   (refine odd, so the particles of the domain lattice sit on nodes).  Each particle paints the
   nodes inside its own lattice cell (side = its spacing) with its detonation speed D; inert
   particles (D = 0) and nodes no particle covers (void) are masked, so no path crosses them.
   Only the window of the grid around the explosive is held (``explosive_window``): the
   nodes outside it are all masked, so the times are those of the whole grid, bit for bit,
   for a fraction of the memory when the explosive is a small part of the domain.
2. Start: a detonator's exact times are set in a small neighbourhood where the straight line is
   the shortest path: the ball of radius r0 (a few g) around a point, around a segment, or the
   slab of width r0 in front of a plane (everything behind a plane lights at t_det, as in the
   straight-line rule).  The ball is widened to reach the explosive when the detonator sits
   just outside it.
3. March: ``skfmm.travel_time`` (second-order stencil) from the edge of that neighbourhood
   (phi = distance - r0, a signed distance, so the first nodes are initialised to second order)
   with the painted speed; T = r0 / D_src + travel time beyond it.
4. Sample: bilinear interpolation of T at the particle positions over the finite corner nodes
   (exactly the node value for particles on nodes).
5. Line of sight: where the sampled time is within snap g / D (snap = 0.5) of the straight-line
   time L / D, the particle sees the detonator through its own explosive (a detour shorter
   than the grid can resolve) and gets the straight-line time, which is then exact.  So a plane
   wave in one explosive (problem 1) gets exactly the straight-line times, and the shadow's
   edge is no worse than the marching error.

Accuracy: first order or better in g near obstacle corners and explosive interfaces (the
masked boundary is resolved to g/2; measured in ``tests/unit/test_huygens.py``), exact for a plane
wave running along a grid axis in one explosive.  HE particles that no path reaches (walled in
by inert material) get t_l = +inf and never light; inert particles get +inf.
"""

from __future__ import annotations

import numpy as np
import skfmm

from ..problem import Detonator
from .detonators import distance, signed_distance


def paint(x: np.ndarray, speed: np.ndarray, spacing: np.ndarray, origin, g: float,
          shape, start=(0, 0)) -> np.ndarray:
    """Speed on the grid nodes origin + (i + 1/2) g: each particle paints the nodes inside
    its cell [x - s/2, x + s/2)^2 (s its spacing); 0 where no explosive particle covers.
    The array holds the window of ``shape`` nodes from node ``start`` of that grid."""
    spd = np.zeros(shape)
    nx, ny = shape
    first = np.asarray(start, np.int64)
    for s in np.unique(spacing):
        sel = np.nonzero(spacing == s)[0]
        lo = np.ceil((x[sel] - s / 2 - np.asarray(origin)) / g - 0.5 - 1e-9).astype(np.int64)
        hi = np.ceil((x[sel] + s / 2 - np.asarray(origin)) / g - 0.5 - 1e-9).astype(np.int64)
        lo -= first
        hi -= first
        m = int(np.max(hi - lo))
        for a in range(m):
            ii = lo[:, 0] + a
            for b in range(m):
                jj = lo[:, 1] + b
                ok = (ii < hi[:, 0]) & (jj < hi[:, 1]) & (ii >= 0) & (ii < nx) & \
                    (jj >= 0) & (jj < ny)
                spd[ii[ok], jj[ok]] = speed[sel[ok]]
    return spd


def sample(T: np.ndarray, x: np.ndarray, origin, g: float, start=(0, 0)) -> np.ndarray:
    """Bilinear interpolation of the node field T (the window from node ``start``, as
    ``paint``) at the points x over its finite corners (+inf where no corner is finite)."""
    nx, ny = T.shape
    f = (x - np.asarray(origin)) / g - 0.5
    i0 = np.floor(f).astype(np.int64)
    w = f - i0
    i0 -= np.asarray(start, np.int64)
    num = np.zeros(len(x))
    den = np.zeros(len(x))
    for di in (0, 1):
        for dj in (0, 1):
            ii = np.clip(i0[:, 0] + di, 0, nx - 1)
            jj = np.clip(i0[:, 1] + dj, 0, ny - 1)
            wk = (w[:, 0] if di else 1.0 - w[:, 0]) * (w[:, 1] if dj else 1.0 - w[:, 1])
            tk = T[ii, jj]
            ok = np.isfinite(tk) & (wk > 1e-12)
            num[ok] += wk[ok] * tk[ok]
            den[ok] += wk[ok]
    out = np.full(len(x), np.inf)
    hit = den > 0
    out[hit] = num[hit] / den[hit]
    return out


#: nodes of masked (non-explosive) margin kept around the explosive in ``explosive_window``
WINDOW_MARGIN = 4


def explosive_window(xh: np.ndarray, sp: np.ndarray, origin, g: float, shape, periodic):
    """(start, shape) of the part of the grid the march needs: the nodes the explosive
    particles xh (spacings sp) paint, with ``WINDOW_MARGIN`` masked nodes around them, the
    whole axis where it is periodic.  Every node outside is masked (no path crosses it), so
    the times in the window are those of the whole grid; the march's memory (several arrays
    of the grid's size) is then that of the explosive's bounding box, not of the domain."""
    start, size = [], []
    for a in range(2):
        if periodic[a] or xh.shape[0] == 0:
            start.append(0)
            size.append(shape[a])
            continue
        o = origin[a]
        lo = int(np.floor(np.min((xh[:, a] - sp / 2 - o) / g - 0.5))) - WINDOW_MARGIN
        hi = int(np.ceil(np.max((xh[:, a] + sp / 2 - o) / g - 0.5))) + WINDOW_MARGIN
        lo, hi = max(lo, 0), min(hi, shape[a])
        start.append(lo)
        size.append(max(hi - lo, 1))
    return tuple(start), tuple(size)


def grid_times(spd: np.ndarray, origin, g: float, det: Detonator, periodic=(False, False),
               band: float = 4.0, start=(0, 0)) -> np.ndarray:
    """Arrival times T (us, from t = 0 at the detonator) on the grid nodes (the window from
    node ``start``, as ``paint``); +inf where the front does not reach (inert, void,
    walled-off explosive)."""
    nx, ny = spd.shape
    X, Y = np.meshgrid(origin[0] + (np.arange(start[0], start[0] + nx) + 0.5) * g,
                       origin[1] + (np.arange(start[1], start[1] + ny) + 0.5) * g,
                       indexing="ij")
    he = spd > 0
    T = np.full(spd.shape, np.inf)
    if not he.any():
        return T
    d = signed_distance(X, Y, det)
    dmin = float(d[he].min())
    if det.type == "plane":
        r0 = max(dmin, 0.0) + band * g
        lit = np.maximum(d, 0.0)
    else:
        r0 = max(dmin + 1.5 * g, band * g)
        lit = d
    near = he & (d <= r0)
    T[near] = lit[near] / spd[near]
    far = he & ~near
    if not far.any():
        return T
    # the explosive speed at the start: the node nearest to the detonator
    d_src = float(spd[he][np.argmin(d[he])])
    phi = np.ma.MaskedArray(d - r0, mask=~he)
    tt = skfmm.travel_time(phi, np.where(he, spd, 1.0), dx=g, order=2,
                           periodic=tuple(bool(p) for p in periodic))
    tt = np.ma.filled(np.ma.masked_invalid(tt), np.inf)
    T[far] = r0 / d_src + tt[far]
    T[far & ~np.isfinite(tt)] = np.inf
    return T


def lighting_times(x: np.ndarray, speed: np.ndarray, detonators: list[Detonator], *,
                   spacing, dx: float, box, refine: int = 3,
                   periodic=(False, False), snap: float = 0.5) -> np.ndarray:
    """t_l = min over detonators of t_det + T(x) for particles with D > 0 (docs/method.md §3);
    +inf for inert particles, unreached explosive and when there is no detonator.

    ``spacing`` (per particle or scalar) is each particle's lattice spacing, ``dx`` the domain
    lattice spacing, ``box`` = ((x0, x1), (y0, y1)) the domain, ``refine`` (odd) the grid
    refinement g = dx / refine, ``periodic`` the periodic axes of the domain, ``snap`` the
    tolerance (in g / D) within which a marched time is replaced by the straight-line time.
    """
    n = x.shape[0]
    t = np.full(n, np.inf)
    he = speed > 0
    if not detonators or not he.any():
        return t
    g = dx / refine
    (x0, x1), (y0, y1) = box
    origin = (x0, y0)
    nx = int(np.ceil((x1 - x0) / g - 1e-9))
    ny = int(np.ceil((y1 - y0) / g - 1e-9))
    # periodicity is exact only when the grid spans the period
    per = tuple(bool(p) and abs(m * g - (hi - lo)) <= 1e-9 * (hi - lo)
                for p, m, lo, hi in zip(periodic, (nx, ny), (x0, y0), (x1, y1), strict=True))
    sp = np.broadcast_to(np.asarray(spacing, float), (n,))
    sp = np.round(sp / dx, 9) * dx  # equal spacings compare equal
    start, shape = explosive_window(x[he], sp[he], origin, g, (nx, ny), per)
    spd = paint(x, np.where(he, speed, 0.0), sp, origin, g, shape, start)
    xh, dh = x[he], speed[he]
    for det in detonators:
        tf = sample(grid_times(spd, origin, g, det, per, start=start), xh, origin, g, start)
        # line of sight: the straight line is then the exact shortest path; where the marched
        # time is within snap * g / D of it, take the straight-line time
        ts = distance(xh, det) / dh
        tf = np.where(np.abs(tf - ts) <= snap * g / dh, ts, tf)
        t[he] = np.minimum(t[he], det.time + tf)
    return t
