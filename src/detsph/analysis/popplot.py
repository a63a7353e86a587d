"""Shock-to-detonation transition of problem 2: front trajectory, run distance x*, Pop plot.

The front is the leading edge of the shock in the explosive: the largest x where the
column-averaged pressure of the HE particles exceeds ``p_front`` (1 GPa by default, far below
any input pressure of the series and far above the preheating ahead of the shock).

Run distance (the standard definition, as in Gibbs & Popolato's wedge-test Pop plots): the
point where the extrapolated initial-shock trajectory meets the detonation trajectory.  The
initial-shock line is fitted over the first ``early`` us (0.4) of the front in the HE, or
over the first half of the time until the front first runs at 0.95 D_CJ if that is shorter
(a fast transition must not bend the initial-shock line), the detonation line over the
points within ``DET_WINDOW`` (1 us) of the first one whose local front speed is above
0.95 D_CJ, and among them only those still that fast (so a front stopped at the end of the
sample does not bend it); x* is measured from the screen/HE interface and t* from the shock's
entry.

The fixed detonation window makes x* a property of the transition, not of how long the run
went on after it.  Behind a fast transition the new detonation is overdriven and slows to
D_CJ over microseconds, so a line fitted to all of a long sample is shallower and meets the
initial-shock line later: on problem 2 at U = 1.35 km/s the 1D grid code gave x* = 2.98 mm
from 8 us of run and 2.22 mm from the first 1 us of detonation, where the SPH run, stopped
about 1.5 us after the transition, gave 2.26 mm (docs/verification/p2_sph_vs_grid.md).
Windows of 0.5-2 us change x* by under 4 % at every point of that series.
For comparison ``speed_criterion`` gives where the front speed first exceeds 0.95 D_CJ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .profiles import column_profile


def front_trajectory(run, dx: float, material: int | None = None, p_front: float = 1.0):
    """(t, x) of the shock front in the explosive over a run's snapshots (only snapshots in
    which the front exists)."""
    ts, xs = [], []
    for s in run:
        mat = s.material
        he = mat == (material if material is not None else mat.max())
        if not np.any(he):
            continue
        x, p = column_profile(s.x[he, 0], s.p[he], dx)
        above = np.nonzero(p >= p_front)[0]
        if above.size:
            ts.append(s.t)
            xs.append(float(x[above[-1]]))
    return np.array(ts), np.array(xs)


def local_speed(t: np.ndarray, x: np.ndarray, half: int = 2) -> np.ndarray:
    """Front speed from linear fits over 2 half + 1 neighbouring points."""
    v = np.full(t.size, np.nan)
    for i in range(t.size):
        a, b = max(0, i - half), min(t.size, i + half + 1)
        if b - a >= 3:
            v[i] = np.polyfit(t[a:b], x[a:b], 1)[0]
    return v


@dataclass
class RunDistance:
    xstar: float            # mm from the interface (NaN: no detonation in the sample)
    tstar: float            # us from the shock's entry
    x_speed: float          # mm where the front speed first exceeds 0.95 D_CJ
    t_speed: float
    u_shock: float          # initial shock speed (km/s)
    d_final: float          # front speed at the end (km/s)


PERSIST = 3  # consecutive fast samples that mark the detonation
DET_WINDOW = 1.0  # us after the onset of detonation over which its line is fitted


def run_distance(t, x, x_interface: float, d_cj: float, early: float = 0.4,
                 window: float = DET_WINDOW) -> RunDistance:
    """x* and t* from a front trajectory (see the module docstring)."""
    nan = float("nan")
    if t.size < 6:
        return RunDistance(nan, nan, nan, nan, nan, nan)
    t0 = t[0]
    tt, xx = t - t0, x - x_interface
    v = local_speed(tt, xx)
    # a detonating front stays fast: the first of PERSIST fast points in a row (a single
    # fast sample, such as the shock's entry into the HE, is not a detonation)
    above = v > 0.95 * d_cj
    run = np.ones(t.size, bool)
    for k in range(PERSIST):
        run[: t.size - k] &= above[k:]
        run[t.size - k:] = False
    fast = np.nonzero(run)[0]
    if fast.size:
        early = min(early, 0.5 * (tt[fast[0]] - tt[0]))
    sel = tt <= tt[0] + early
    if sel.sum() < 3:
        sel = np.arange(t.size) < 3
    a1, b1 = np.polyfit(tt[sel], xx[sel], 1)
    d_final = float(v[np.isfinite(v)][-1])
    if fast.size == 0:
        return RunDistance(nan, nan, nan, nan, float(a1), d_final)
    i0 = fast[0]
    # the detonation line: the points within ``window`` of the onset that still run at
    # 0.95 D_CJ (not those where the front has reached the far end of the sample)
    det = (np.arange(t.size) >= i0) & (tt <= tt[i0] + window) & (v > 0.95 * d_cj)
    if det.sum() < 3:
        return RunDistance(nan, nan, float(xx[i0]), float(tt[i0]), float(a1), d_final)
    a2, b2 = np.polyfit(tt[det], xx[det], 1)
    tstar = (b1 - b2) / (a2 - a1)
    return RunDistance(float(a1 * tstar + b1), float(tstar), float(xx[i0]), float(tt[i0]),
                       float(a1), d_final)


def power_fit(p: np.ndarray, xstar: np.ndarray) -> tuple[float, float]:
    """(a, b) of log10(P/GPa) = a - b log10(x*/mm), the form of the fits in
    ``detsph/data/popplot_fits.csv``."""
    ok = np.isfinite(p) & np.isfinite(xstar) & (xstar > 0)
    slope, icpt = np.polyfit(np.log10(xstar[ok]), np.log10(p[ok]), 1)
    return float(icpt), float(-slope)
