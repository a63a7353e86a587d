"""Neighbour search: a parallel cell-linked list building a Verlet (CSR) list with a skin.

Pairs (i, j) are kept when r_ij < 2 max(h_i, h_j) + skin, so the list stays complete until the
particles have moved, or their h has grown, by more than the skin allows
(``needs_rebuild``: 2 max|dx| + 2 max(dh) >= skin).  Only real particles (the first n) get a
list; their neighbours may be ghosts (indices >= n).  ``brute_force`` is the O(N^2) reference the
tests compare against.
"""

from __future__ import annotations

import numpy as np

from .jit import njit, prange
from .kernels import SUPPORT


@njit
def bin_particles(x, lo_x, lo_y, cell, ncx, ncy):
    """Counting sort of all particles into cells; returns (order, start) with cell k holding
    order[start[k]:start[k+1]]."""
    n = x.shape[0]
    cid = np.empty(n, np.int64)
    count = np.zeros(ncx * ncy + 1, np.int64)
    for i in range(n):
        cx = min(max(int((x[i, 0] - lo_x) / cell), 0), ncx - 1)
        cy = min(max(int((x[i, 1] - lo_y) / cell), 0), ncy - 1)
        cid[i] = cx * ncy + cy
        count[cid[i] + 1] += 1
    start = np.cumsum(count)
    fill = start[:-1].copy()
    order = np.empty(n, np.int64)
    for i in range(n):
        order[fill[cid[i]]] = i
        fill[cid[i]] += 1
    return order, start


@njit(parallel=True)
def _scan(n, x, h, skin, order, start, lo_x, lo_y, cell, ncx, ncy, offsets, nbr, fill):
    """Count (fill=False) or write (fill=True) the neighbours of each real particle."""
    for i in prange(n):
        xi, yi, hi = x[i, 0], x[i, 1], h[i]
        cx = min(max(int((xi - lo_x) / cell), 0), ncx - 1)
        cy = min(max(int((yi - lo_y) / cell), 0), ncy - 1)
        k = offsets[i] if fill else 0
        for ax in range(max(cx - 1, 0), min(cx + 2, ncx)):
            for ay in range(max(cy - 1, 0), min(cy + 2, ncy)):
                c = ax * ncy + ay
                for q in range(start[c], start[c + 1]):
                    j = order[q]
                    if j == i:
                        continue
                    dx = xi - x[j, 0]
                    dy = yi - x[j, 1]
                    rc = SUPPORT * max(hi, h[j]) + skin
                    if dx * dx + dy * dy < rc * rc:
                        if fill:
                            nbr[k] = j
                        k += 1
        if not fill:
            offsets[i + 1] = k


def build(x: np.ndarray, h: np.ndarray, n: int, skin: float):
    """CSR Verlet list of the first n particles among all of ``x`` (real then ghosts).

    Returns (offsets, nbr): the neighbours of i are nbr[offsets[i]:offsets[i+1]].
    """
    cell = SUPPORT * float(h.max()) + skin
    lo = x.min(axis=0) - 1e-9 * cell
    span = x.max(axis=0) - lo
    ncx = max(int(span[0] / cell) + 1, 1)
    ncy = max(int(span[1] / cell) + 1, 1)
    order, start = bin_particles(x, lo[0], lo[1], cell, ncx, ncy)
    offsets = np.zeros(n + 1, np.int64)
    dummy = np.empty(0, np.int64)
    _scan(n, x, h, skin, order, start, lo[0], lo[1], cell, ncx, ncy, offsets, dummy, False)
    offsets = np.cumsum(offsets)
    nbr = np.empty(offsets[-1], np.int64)
    _scan(n, x, h, skin, order, start, lo[0], lo[1], cell, ncx, ncy, offsets, nbr, True)
    return offsets, nbr


@njit(parallel=True)
def _drift(n, x, x0, h, h0):
    dmax = 0.0
    hmax = 0.0
    for i in prange(n):
        dx = x[i, 0] - x0[i, 0]
        dy = x[i, 1] - x0[i, 1]
        dmax = max(dmax, dx * dx + dy * dy)
        hmax = max(hmax, h[i] - h0[i])
    return np.sqrt(dmax), hmax


def needs_rebuild(x, x_built, h, h_built, skin: float) -> bool:
    """True when some pair within 2 max(h) might be missing from a list built at x_built."""
    n = x_built.shape[0]
    d, dh = _drift(n, x, x_built, h, h_built)
    return 2.0 * d + 2.0 * dh >= skin


def spatial_order(x: np.ndarray, cell: float) -> np.ndarray:
    """A permutation that sorts particles by cell (x-major), for memory locality."""
    lo = x.min(axis=0)
    span = x.max(axis=0) - lo
    ncy = max(int(span[1] / cell) + 1, 1)
    ncx = max(int(span[0] / cell) + 1, 1)
    order, _ = bin_particles(x, lo[0], lo[1], cell, ncx, ncy)
    return order


def brute_force(x: np.ndarray, h: np.ndarray, n: int, skin: float) -> list[set[int]]:
    """O(N^2) reference: the neighbour set of each of the first n particles."""
    out = []
    for i in range(n):
        r = np.hypot(x[:, 0] - x[i, 0], x[:, 1] - x[i, 1])
        rc = SUPPORT * np.maximum(h[i], h) + skin
        s = set(np.nonzero(r < rc)[0].tolist())
        s.discard(i)
        out.append(s)
    return out
