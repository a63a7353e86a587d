"""Problem 1 study (plane CJ detonation, docs/method.md §7): ``detsph study p1``.

Runs n = 300, 1500 and 3000 and measures each output time against the exact CJ + Taylor-wave
solution (``detsph.reference.cj``, ``detsph.analysis.p1``): the paper's figures 1 and 2 and a
table of errors with the observed order of the L1 pressure error.  The resolutions are
independent runs (``workflows.executor`` can run them in parallel); a finished run of the same
resolved deck in ``DIR/n<N>`` is reused.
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
from .executor import Executor, Task
from .reuse import finished_run

P1_RESOLUTIONS = (300, 1500, 3000)


def _p1_problem(n: int, overrides: list[str]):
    return load_deck("p1", [*overrides, f"resolution.n={n}"])


def run_p1(n: int, overrides: list[str], d: str, progress: bool = False) -> dict:
    """One resolution of the study (a task of ``workflows.executor``): run problem 1 at n
    into d, or reuse a finished run of the same deck there; its manifest."""
    prob = _p1_problem(n, overrides)
    man = finished_run(d, prob)
    if man is None:
        man = Simulation(prob).run(d, progress=progress, overwrite=True).manifest
    return man


def study_p1(out: Path, overrides: list[str] | None = None, resolutions=P1_RESOLUTIONS,
             progress: bool = True, executor: Executor | None = None) -> list[dict]:
    """Problem 1 at n = 300, 1500, 3000: pressure profiles at t = 1.5 and 3 us against the exact
    CJ + Taylor-wave solution (the paper's figures 1 and 2) and a table of errors with the
    observed order of the L1 pressure error.  A finished run of the same resolved deck is
    reused (``workflows.reuse``); ``executor`` runs the resolutions (default: one after
    another here)."""
    out = Path(out).absolute()
    out.mkdir(parents=True, exist_ok=True)
    executor = executor or Executor()
    overrides = list(overrides or [])
    mans = executor.run([Task(f"n={n}", run_p1, (n, overrides, str(out / f"n{n}"),
                                                  progress and executor.in_process))
                         for n in resolutions])
    rows, runs = [], {}
    for n, man in zip(resolutions, mans, strict=True):
        prob = _p1_problem(n, overrides)
        run = read_run(out / f"n{n}")
        runs[n] = (prob, run)
        for snap in run[1:]:
            m = p1_analysis.measure(snap, prob.domain.dx, prob.boundary.left)
            m.update(n=n, wall_s=man["wall_s"], steps=man["steps"], particles=man["particles"],
                     energy_error=man["energy_error"], variable_h=prob.sph.variable_h,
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
