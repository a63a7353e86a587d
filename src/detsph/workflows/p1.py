"""Problem 1 study (plane CJ detonation, docs/method.md §7): ``detsph study p1``.

Runs n = 300, 1500 and 3000 and measures each output time against the exact CJ + Taylor-wave
solution (``detsph.reference.cj``, ``detsph.analysis.p1``): the paper's figures 1 and 2 and a
table of errors with the observed order of the L1 pressure error.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from ..analysis import p1 as p1_analysis
from ..analysis.render import line_profile
from ..deck import load_deck
from ..io import read_run
from ..plots import pressure_profiles
from ..solver.simulation import Simulation

P1_RESOLUTIONS = (300, 1500, 3000)


def study_p1(out: Path, overrides: list[str] | None = None, resolutions=P1_RESOLUTIONS,
             progress: bool = True) -> list[dict]:
    """Problem 1 at n = 300, 1500, 3000: pressure profiles at t = 1.5 and 3 us against the exact
    CJ + Taylor-wave solution (the paper's figures 1 and 2) and a table of errors with the
    observed order of the L1 pressure error."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows, runs = [], {}
    for n in resolutions:
        prob = load_deck("p1", list(overrides or []) + [f"resolution.n={n}"])
        d = out / f"n{n}"
        res = Simulation(prob).run(d, progress=progress, overwrite=True)
        run = read_run(d)
        runs[n] = (prob, run)
        for snap in run[1:]:
            m = p1_analysis.measure(snap, prob.domain.dx, prob.boundary.left)
            m.update(n=n, wall_s=res.wall_s, steps=res.steps, particles=res.particles,
                     energy_error=res.energy_error, variable_h=prob.sph.variable_h,
                     h_factor=prob.sph.h_factor)
            rows.append(m)
    # observed order of the L1 error between successive resolutions, per output time
    for r in rows:
        prev = [q for q in rows if q["t"] == r["t"] and q["n"] < r["n"]]
        if prev:
            q = max(prev, key=lambda z: z["n"])
            r["l1_order"] = math.log(q["l1_p"] / r["l1_p"]) / math.log(r["n"] / q["n"])
    keys = ["n", "t", "boundary", "variable_h", "h_factor", "particles", "steps", "wall_s",
            "D_t", "front_half", "front_half_err", "front_075", "front_075_err", "peak_ratio",
            "plateau", "plateau_err", "p_surface", "p_surface_err", "l1_p", "l1_p_rel",
            "l1_order", "energy_error"]
    with (out / "p1_errors.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    (out / "p1_errors.json").write_text(json.dumps(rows, indent=1, default=float))
    _p1_figures(out, runs)
    return rows


def axis_profile(snap, dx: float):
    """(x, p) on the strip's mid-line: the SPH interpolant of the pressure
    (:func:`detsph.analysis.render.line_profile`) at two points per particle spacing, what the
    figures draw (the measures use the column averages of :mod:`detsph.analysis.p1`)."""
    lo, hi = snap.x.min(axis=0), snap.x.max(axis=0)
    y = 0.5 * (lo[1] + hi[1])
    n = max(int((hi[0] - lo[0]) / (0.5 * dx)) + 1, 2)
    s, p = line_profile(snap, "p", (lo[0], y), (hi[0], y), n)
    return lo[0] + s, p


def _p1_figures(out: Path, runs: dict) -> None:
    cj = p1_analysis.P1_CJ
    nmax = max(runs)
    prob, run = runs[nmax]
    bnd = prob.boundary.left
    exact, curves = [], []
    for snap in run[1:]:
        x, p = axis_profile(snap, prob.domain.dx)
        xe = np.linspace(0.0 if bnd == "wall" else x.min(), x.max(), 2000)
        exact.append((f"exact, t = {snap.t:g} us", xe, cj.profile(xe, snap.t, bnd)["p"]))
        curves.append((f"SPH n = {nmax}, t = {snap.t:g} us", x, p))
    pressure_profiles(curves, exact, cj.p_cj, out / "p1_profiles.png",
                      f"Problem 1: pressure profiles, {bnd} at x = 0 (paper fig. 1)")
    curves = []
    for n, (prob, run) in sorted(runs.items()):
        for snap in run[1:]:
            x, p = axis_profile(snap, prob.domain.dx)
            curves.append((f"SPH n = {n}, t = {snap.t:g} us", x, p))
    pressure_profiles(curves, exact, cj.p_cj, out / "p1_convergence.png",
                      "Problem 1: convergence with n (paper fig. 2)")
