"""Neighbour search: a parallel cell-linked list building a Verlet (CSR) list with a skin.

Pairs (i, j) are kept when r_ij < 2 max(h_i, h_j) + skin, so the list stays complete until the
particles have moved, or their h has grown, by more than the skin allows
(``needs_rebuild``: 2 max|dx| + 2 max(dh) >= skin).  Only real particles (the first n) get a
list; their neighbours may be ghosts (indices >= n).  ``brute_force`` is the O(N^2) reference the
tests compare against.

The solver uses the **half list** (``half=True``): i lists only j > i (every ghost, and the real
particles after it), so each real pair appears once and the pair loop evaluates it once and adds
it to both particles (``hydro.classic``).  To do that in parallel without races, ``strips`` cuts
the index range into consecutive strips such that every pair of strip s has its j in strip s or
s + 1: all even strips can then run at once (strip s writes to s and s + 1 only), then all odd
ones.  The cut depends on the list and n only, never on the thread count, so the summation
order, and hence every result bit, is the same with any number of threads.  Indices are 32-bit.
"""

from __future__ import annotations

from typing import NamedTuple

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
def _scan(n, x, h, skin, order, start, lo_x, lo_y, cell, ncx, ncy, offsets, nbr, fill, half):
    """Count (fill=False) or write (fill=True) the neighbours of each real particle (only
    those with a larger index with ``half``)."""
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
                    if j == i or (half and j < i):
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


def build(x: np.ndarray, h: np.ndarray, n: int, skin: float, half: bool = False):
    """CSR Verlet list of the first n particles among all of ``x`` (real then ghosts), by a
    plain two-pass search over all 9 cells: the reference ``build_half`` (the solver's) is
    tested against, and the full list for diagnostics.

    Returns (offsets, nbr): the neighbours of i are nbr[offsets[i]:offsets[i+1]] (int32);
    with ``half`` only those j > i (module docstring).
    """
    if x.shape[0] >= 2**31:
        raise ValueError("more than 2^31 particles: the neighbour indices are 32-bit")
    g = grid(x, h, skin)
    order, start = bin_particles(x, g.lo_x, g.lo_y, g.cell, g.ncx, g.ncy)
    args = (n, x, h, skin, order, start, g.lo_x, g.lo_y, g.cell, g.ncx, g.ncy)
    offsets = np.zeros(n + 1, np.int64)
    _scan(*args, offsets, np.empty(0, np.int32), False, half)
    offsets = np.cumsum(offsets)
    nbr = np.empty(offsets[-1], np.int32)
    _scan(*args, offsets, nbr, True, half)
    return offsets, nbr


class Grid(NamedTuple):
    """The cell grid of a neighbour search: cells of side ``cell`` >= the interaction range,
    ``ncx`` x ``ncy`` of them from (lo_x, lo_y); cell id cx * ncy + cy (x-major)."""

    lo_x: float
    lo_y: float
    cell: float
    ncx: int
    ncy: int


@njit(parallel=True)
def _bounds(x, h):
    """(min x, min y, max x, max y, max h) in one pass (NumPy's x.min(axis=0) on an (N, 2)
    array takes the slow path: 20 times longer)."""
    x0 = np.inf
    y0 = np.inf
    x1 = -np.inf
    y1 = -np.inf
    hm = -np.inf
    for i in prange(x.shape[0]):
        x0 = min(x0, x[i, 0])
        y0 = min(y0, x[i, 1])
        x1 = max(x1, x[i, 0])
        y1 = max(y1, x[i, 1])
        hm = max(hm, h[i])
    return x0, y0, x1, y1, hm


def grid(x: np.ndarray, h: np.ndarray, skin: float) -> Grid:
    """The grid covering all of ``x`` (real and ghosts) for the range 2 max(h) + skin."""
    return grid_of_bounds(*_bounds(x, h), skin)


def grid_of_bounds(x0: float, y0: float, x1: float, y1: float, hm: float, skin: float) -> Grid:
    """``grid`` from the bounding box and the largest h (the GPU backend reduces them on the
    device)."""
    cell = SUPPORT * hm + skin
    lo_x, lo_y = x0 - 1e-9 * cell, y0 - 1e-9 * cell
    return Grid(lo_x, lo_y, cell, max(int((x1 - lo_x) / cell) + 1, 1),
                max(int((y1 - lo_y) / cell) + 1, 1))


def sort_by_cell(x: np.ndarray, g: Grid):
    """(the permutation that sorts the particles of ``x`` by cell id of ``g``, stable; the
    bins of the particles once put in that order): the bins are (arange(n), the cell
    starts), what ``bin_particles`` gives on the sorted positions (the stable sort of cell
    ids already in order is the identity), so ``build_half`` need not bin the reals
    again."""
    order, start = bin_particles(x, g.lo_x, g.lo_y, g.cell, g.ncx, g.ncy)
    return order, (np.arange(x.shape[0]), start)


@njit(inline="always")
def _near(xi, yi, hi, x, h, j, skin):
    """Whether particle j lies within 2 max(h_i, h_j) + skin of (xi, yi)."""
    dx = xi - x[j, 0]
    dy = yi - x[j, 1]
    rc = SUPPORT * max(hi, h[j]) + skin
    return dx * dx + dy * dy < rc * rc


@njit(inline="always")
def _take(xi, yi, hi, x, h, j, skin, r, k, cap, slab):
    """Row r's k-th entry j if j is near (``_near``); the row's new length."""
    if _near(xi, yi, hi, x, h, j, skin):
        if k < cap:
            slab[r, k] = j
        k += 1
    return k


@njit(parallel=True)
def _scan_half(i0, i1, n, x, h, skin, rorder, rstart, gorder, gstart, lo_x, lo_y, cell, ncx,
               ncy, ordered, cap, slab, count):
    """The half list of each real particle i in [i0, i1) into row i - i0 of ``slab`` (up to
    ``cap``; the true count goes to count[i]), cell by cell: a cell's real candidates, then
    its ghosts.  Real candidates come from the real particles' bins, only j > i; ghosts (all
    j > i) from their own bins.

    With ``ordered`` (the reals sorted by cell id of this grid, so their bins are the
    identity) the cells before i's hold only j < i and are skipped, i's own cell is read from
    i + 1, and a run of cells of one column without ghosts is one stretch of indices, read
    straight through: the same entries in the same order as cell by cell."""
    for r in prange(i1 - i0):
        i = i0 + r
        xi, yi, hi = x[i, 0], x[i, 1], h[i]
        cx = min(max(int((xi - lo_x) / cell), 0), ncx - 1)
        cy = min(max(int((yi - lo_y) / cell), 0), ncy - 1)
        ay0, ay1 = max(cy - 1, 0), min(cy + 2, ncy)
        k = 0
        for ax in range(max(cx - 1, 0), min(cx + 2, ncx)):
            if ordered:
                # the cells behind i's (its column's left, its own column's lower ones):
                # their ghosts only
                c0 = ax * ncy + (ay1 if ax < cx else cy if ax == cx else ay0)
                for c in range(ax * ncy + ay0, c0):
                    for q in range(gstart[c], gstart[c + 1]):
                        k = _take(xi, yi, hi, x, h, n + gorder[q], skin, r, k, cap, slab)
                if ax < cx:
                    continue
                c1 = ax * ncy + ay1
                lo = rstart[c0] if ax > cx else i + 1
                if gstart[c0] == gstart[c1]:  # no ghosts in these cells: one stretch
                    for j in range(lo, rstart[c1]):
                        k = _take(xi, yi, hi, x, h, j, skin, r, k, cap, slab)
                    continue
                for c in range(c0, c1):
                    for j in range(max(rstart[c], lo), rstart[c + 1]):
                        k = _take(xi, yi, hi, x, h, j, skin, r, k, cap, slab)
                    for q in range(gstart[c], gstart[c + 1]):
                        k = _take(xi, yi, hi, x, h, n + gorder[q], skin, r, k, cap, slab)
                continue
            for ay in range(ay0, ay1):
                c = ax * ncy + ay
                for q in range(rstart[c], rstart[c + 1]):
                    j = rorder[q]
                    if j > i:
                        k = _take(xi, yi, hi, x, h, j, skin, r, k, cap, slab)
                for q in range(gstart[c], gstart[c + 1]):
                    k = _take(xi, yi, hi, x, h, n + gorder[q], skin, r, k, cap, slab)
        count[i] = k


@njit(parallel=True)
def _compact(i0, i1, n, slab, offsets, nbr, far):
    """Rows i0..i1 of ``slab`` into the list, and each row's largest real neighbour index
    into ``far`` (``_far``'s, read on the way)."""
    for r in prange(i1 - i0):
        i = i0 + r
        o = offsets[i]
        f = -1
        for k in range(offsets[i + 1] - o):
            j = slab[r, k]
            nbr[o + k] = j
            if j < n and j > f:
                f = j
        far[i] = max(f, i)


#: particles a block of the half-list build scans at once (its scratch rows: BLOCK x cap)
BLOCK = 1 << 15


def build_half(x: np.ndarray, h: np.ndarray, n: int, skin: float, g: Grid,
               ordered: bool = False, cap: int = 32, size_hint: int = 0,
               block: int = BLOCK, bins=None, far=None):
    """The half list (j > i) of the first n particles among all of ``x`` (real then ghosts),
    in one pass, ``block`` particles at a time, into scratch rows of ``cap`` (a block is
    scanned again, wider, if a row overflows), each block compacted into the list as it is
    done.  The list's buffer starts at ``size_hint`` entries (the caller's last list size;
    default 16 a particle) and grows by half when short, so the peak memory is the list and
    one block's rows, not rows of ``cap`` for every particle.  ``ordered``: the first n
    particles are sorted by cell id of ``g`` (``sort_by_cell``), which lets the scan skip the
    cells behind each particle.  Rows do not depend on the blocking.  ``bins``: the reals'
    (order, start) on ``g`` when the caller has them (``sort_by_cell``).  ``far`` (n int64),
    if given, receives each particle's largest real neighbour index, for ``strips``.

    Returns (offsets, nbr, width): CSR as ``build``, and the widest row (the next call's cap).
    """
    if x.shape[0] >= 2**31:
        raise ValueError("more than 2^31 particles: the neighbour indices are 32-bit")
    rorder, rstart = bins if bins is not None else \
        bin_particles(x[:n], g.lo_x, g.lo_y, g.cell, g.ncx, g.ncy)
    gorder, gstart = bin_particles(x[n:], g.lo_x, g.lo_y, g.cell, g.ncx, g.ncy)
    count = np.empty(n, np.int64)
    offsets = np.zeros(n + 1, np.int64)
    buf = np.empty(max(size_hint or 16 * n, 1), np.int32)
    slab = np.empty((min(block, n), cap), np.int32)
    if far is None:
        far = np.empty(n, np.int64)
    i0 = 0
    while i0 < n:
        i1 = min(i0 + block, n)
        _scan_half(i0, i1, n, x, h, skin, rorder, rstart, gorder, gstart, g.lo_x, g.lo_y,
                   g.cell, g.ncx, g.ncy, ordered, cap, slab, count)
        width = int(count[i0:i1].max())
        if width > cap:  # a row overflowed: this block again, with rows that wide
            cap = width
            slab = np.empty((min(block, n), cap), np.int32)
            continue
        np.cumsum(count[i0:i1], out=offsets[i0 + 1:i1 + 1])
        offsets[i0 + 1:i1 + 1] += offsets[i0]
        if offsets[i1] > buf.shape[0]:
            grown = np.empty(max(int(offsets[i1]), int(1.5 * buf.shape[0])), np.int32)
            grown[:offsets[i0]] = buf[:offsets[i0]]
            buf = grown
        _compact(i0, i1, n, slab, offsets, buf, far)
        i0 = i1
    width = int(count.max()) if n else 0
    return offsets, buf[:offsets[n]], width


#: the smallest strip of the pair-loop colouring (more strips than threads balance the load)
STRIP_MIN = 512


@njit(parallel=True)
def _far(n, offsets, nbr, far):
    """The largest real neighbour index of each particle (itself if none is larger)."""
    for i in prange(n):
        f = -1
        for q in range(offsets[i], offsets[i + 1]):
            j = nbr[q]
            if j < n and j > f:
                f = j
        far[i] = max(f, i)


@njit
def _cut(n, far, size):
    b = [0, min(size, n)]
    while b[-1] < n:
        s = len(b) - 2  # strip s = [b[s], b[s+1]) is complete; choose b[s+2]
        reach = 0
        for i in range(b[s], b[s + 1]):
            reach = max(reach, far[i])
        b.append(min(n, max(b[-1] + size, reach + 1)))
    out = np.empty(len(b), np.int64)
    for k in range(len(b)):
        out[k] = b[k]
    return out


def strips(offsets: np.ndarray, nbr: np.ndarray, n: int, far=None) -> np.ndarray:
    """Strip boundaries b (b[0] = 0, b[-1] = n) of a half list: every real neighbour j of an
    i in [b[s], b[s+1]) lies below b[s+2], so strips of one parity never write to the same
    particle (module docstring).  The size target depends on n only.  ``far``: the list's
    largest real neighbour of each particle, if ``build_half`` gave it."""
    size = max(STRIP_MIN, n // 64)
    if far is None:
        far = np.empty(n, np.int64)
        _far(n, offsets, nbr, far)
    return _cut(n, far, size)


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


def full_sets(offsets: np.ndarray, nbr: np.ndarray, n: int, i: int) -> set[int]:
    """All neighbours of particle i (indices into real + ghost) from a half list: those it
    lists, and the real particles that list it."""
    own = set(nbr[offsets[i]:offsets[i + 1]].tolist())
    listed_by = np.nonzero(nbr[:offsets[i]] == i)[0]
    owners = np.searchsorted(offsets, listed_by, side="right") - 1
    return own | set(owners.tolist())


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
