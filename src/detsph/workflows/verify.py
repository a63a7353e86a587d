"""Verification problems as library functions, shared by the tests and ``detsph verify``.

Each function runs one problem at one resolution and returns its figures of merit measured
against an independent reference: an exact solution (Sod: Toro's exact Riemann solver; Noh
1987; Sedov by Kamm & Timmes 2007; the CJ + Taylor wave of problem 1) or a published number.

Each run is computed once per process (``once``): the runs are deterministic, so the tests of
``tests/verification`` and ``detsph verify`` in the same process share them; every call gets
its own copy of the result.
"""

from __future__ import annotations

import copy
import csv
import functools
import json
import os
import time
from pathlib import Path

import numpy as np

from .. import materials
from ..analysis import column_profile, l1_error, leading_crossing
from ..analysis.p1 import P1_CJ, measure, profiles
from ..analysis.popplot import FrontRecorder, run_distance
from ..deck import load_deck, problem_from_dict
from ..errors import InstabilityError
from ..geometry import build_particles
from ..particles import Particles
from ..plots import verification_figure
from ..reference.hugoniot import cj_state, eos_functions, shock_state
from ..reference.lagrange1d import run_deck
from ..reference.noh import noh_exact, noh_post_shock_density, noh_shock_radius
from ..reference.riemann import sod_exact
from ..reference.sedov import sedov_exact, sedov_shock_radius
from ..reference.taylor import diverging_profile
from ..solver.simulation import Simulation
from ..version import __version__
from .executor import Executor, Task
from .p2 import P2_INTERFACE, al_screen_state, grid_front, steady_stop
from .reuse import code_stamp, same_code


def once(fn):
    """Compute ``fn(*args)`` once per process for each argument tuple; return copies."""
    cached = functools.cache(fn)

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        return copy.deepcopy(cached(*args, **kwargs))

    wrapper.cache_clear = cached.cache_clear
    return wrapper


# ----------------------------------------------------------------------------- Sod
#: Sod (1978) as two regions of an ideal gas 1.4: p = (gamma - 1) rho e gives 1 and 0.1
SOD_REGIONS = [{"material": "gas", "x": ["0 mm", "0.5 mm"], "energy": "2.5 kJ/g"},
               {"material": "gas", "x": ["0.5 mm", "1 mm"], "density": "0.125 g/cm3",
                "energy": "2 kJ/g"}]
#: SPH settings for Sod: variable h (the rarefaction expands the gas 2.35x) and the smoothed
#: initial density (an 8:1 jump ejects the light particles, ``hydro.classic.shepard_density``)
SOD_SPH = {"alpha": 1.0, "beta": 2.0, "h_factor": 1.33, "variable_h": True,
           "initial_density": "smoothed"}


def strip_deck(n=200, rows=4, length="1 mm", end="0.2 us", left="wall", right="wall",
               regions=None, material=None, sph=None, times=()):
    """A gas strip along x, periodic in y (ideal gas 1.4 unless told)."""
    return {
        "problem": {"name": "strip"},
        "time": {"end": end, "cfl": 0.3},
        "resolution": {"n": n},
        "domain": {"x": ["0 mm", length], "rows": rows},
        "boundary": {"left": left, "right": right, "bottom": "periodic", "top": "periodic"},
        "sph": sph or {"alpha": 1.0, "beta": 2.0, "h_factor": 1.33},
        "output": {"times": list(times)},
        "materials": {"gas": material or {"from": "ideal-gas-1.4"}},
        "regions": regions or [{"material": "gas"}],
    }


def sod_problem(n: int, sph: dict | None = None):
    return problem_from_dict(strip_deck(n=n, rows=4, regions=SOD_REGIONS, end="0.2 us",
                                        sph=sph))


def _sod_l1(x, rho, u, p) -> dict:
    ex = dict(zip(("rho", "u", "p"), sod_exact(x, 0.2)[:3], strict=True))
    return {k: l1_error(x, f, ex[k], 0.1, 0.9) for k, f in (("rho", rho), ("u", u), ("p", p))}


@once
def sod_sph(n: int) -> dict:
    """Sod with SPH on a 4-row strip: L1 of rho, u, p over 0.1 <= x <= 0.9 at t = 0.2."""
    prob = sod_problem(n, SOD_SPH)
    sim = Simulation(prob)
    sim.run(progress=False)
    p, dx = sim.particles, prob.domain.dx
    cols = [column_profile(p.x[:, 0], f, dx) for f in (p.rho, p.v[:, 0], p.p)]
    out = _sod_l1(cols[0][0], cols[0][1], cols[1][1], cols[2][1])
    out["energy"] = sim.energy_error()
    out["profile"] = (cols[0][0], cols[0][1], cols[1][1], cols[2][1])
    return out


@once
def sod_grid(n: int) -> dict:
    """Sod with the 1D Lagrangian code (n cells): the same L1 errors."""
    res = run_deck(sod_problem(n))
    pr = res.at(0.2)
    out = _sod_l1(pr.x, pr.rho, pr.u, pr.p)
    out["energy"] = res.energy_error
    out["profile"] = (pr.x, pr.rho, pr.u, pr.p)
    return out


# ----------------------------------------------------------------------------- Noh, Sedov
GAS_53 = {"rho0": "1 g/cm3", "eos": {"type": "polytropic", "gamma": 1.6666666667},
          "description": "ideal monatomic gas, gamma = 5/3 (Noh problem)",
          "source": "W. F. Noh, J. Comput. Phys. 72 (1987) 78"}
NOH_T = 0.6
SEDOV_T = 0.1
SEDOV_SIGMA = 0.03


def quarter_disc_problem(n: int, L: float, end: float, material: dict, sph: dict,
                         extra: dict | None = None):
    """A quarter plane [0, L]^2 with symmetry planes at x = 0 and y = 0, free outer sides,
    filled with the particles of the quarter disc r < L (``extra``: more deck sections)."""
    deck = {
        "problem": {"name": "quarter"},
        "time": {"end": f"{end} us", "cfl": 0.3},
        "resolution": {"n": n},
        "domain": {"x": ["0 mm", f"{L} mm"], "y": ["0 mm", f"{L} mm"]},
        "boundary": {"left": "symmetry", "bottom": "symmetry", "right": "free", "top": "free"},
        "sph": sph,
        "materials": {"gas": material},
        "regions": [{"material": "gas"}],
        **(extra or {}),
    }
    prob = problem_from_dict(deck)
    p = build_particles(prob)
    keep = np.hypot(p.x[:, 0], p.x[:, 1]) < L
    p.permute(keep)
    p.id[:] = np.arange(p.n)
    return prob, p


def radial_profile(p: Particles, f: np.ndarray, dx: float):
    """Shell means of f in bins of |x| of width dx."""
    return column_profile(np.hypot(p.x[:, 0], p.x[:, 1]), f, dx)


@once
def noh_sph(n: int) -> dict:
    """2D cylindrical Noh (gamma 5/3) at t = 0.6: post-shock plateau (mean rho over
    [0.3, 0.8] r_s; exact 16), shock radius (rho = 10 crossing; exact 0.2), pre-shock error,
    L1 of rho over [0, 1.5 r_s] relative to the post-shock density 16."""
    prob, p = quarter_disc_problem(n, 1.0, NOH_T, GAS_53,
                                   {"alpha": 1.0, "beta": 2.0, "h_factor": 1.33})
    r = np.hypot(p.x[:, 0], p.x[:, 1])
    p.v[:] = -p.x / r[:, None]
    sim = Simulation(prob, p)
    sim.run(progress=False)
    rc, rho = radial_profile(sim.particles, sim.particles.rho, prob.domain.dx)
    rs = float(noh_shock_radius(NOH_T))
    band = (rc >= 0.3 * rs) & (rc <= 0.8 * rs)
    near = rc < 2.5 * rs
    ahead = (rc > 1.5 * rs) & (rc < 1.75 * rs)
    exact = noh_exact(rc, NOH_T)["rho"]
    pre_err = np.abs(rho[ahead] / exact[ahead] - 1.0).max()
    return {"plateau": float(rho[band].mean()),
            "shock": leading_crossing(rc[near], rho[near], 10.0),
            "l1": l1_error(rc, rho, exact, 0.0, 1.5 * rs) / 16.0,
            "pre_shock": float(pre_err), "energy": sim.energy_error(), "profile": (rc, rho)}


def _sedov_quarter(n: int, sph: dict, extra: dict | None = None):
    """The 2D Sedov run on the quarter disc r < 0.4 (E0/4 = 1/4 on the quarter plane,
    deposited as a Gaussian of width SEDOV_SIGMA), run to SEDOV_T: (problem, simulation)."""
    prob, p = quarter_disc_problem(n, 0.4, SEDOV_T, {"from": "ideal-gas-1.4"}, sph, extra)
    r = np.hypot(p.x[:, 0], p.x[:, 1])
    w = np.where(r < 3 * SEDOV_SIGMA, np.exp(-(r / SEDOV_SIGMA) ** 2), 0.0)
    p.e[:] = 0.25 * w / np.sum(p.mass * w)
    sim = Simulation(prob, p)
    sim.run(progress=False)
    return prob, sim


@once
def sedov_sph(n: int) -> dict:
    """2D cylindrical Sedov (gamma 1.4, E0 = 1 per unit length, a Gaussian deposit of width
    0.03) at t = 0.1: shock radius (half-maximum crossing; exact 0.3175), peak density (exact
    6), L1 of rho inside the shock, blast energy."""
    prob, sim = _sedov_quarter(n, {"alpha": 1.0, "beta": 2.0, "h_factor": 2.0})
    q = sim.particles
    rc, rho = radial_profile(q, q.rho, prob.domain.dx)
    rs = float(sedov_shock_radius(SEDOV_T, 1.0))
    exact = sedov_exact(rc, SEDOV_T, 1.0)["rho"]
    blast = 4.0 * (0.5 * np.sum(q.mass * np.sum(q.v ** 2, axis=1)) + np.sum(q.mass * q.e))
    return {"shock": leading_crossing(rc, rho, 0.5 * (1.0 + rho.max())),
            "peak": float(rho.max()), "l1": l1_error(rc, rho, exact, 0.0, rs),
            "blast_energy": float(blast), "energy": sim.energy_error(), "profile": (rc, rho)}


# ----------------------------------------------------------------------------- RZ geometry
def _rz_deck(n: int, x: tuple[float, float], y: tuple[float, float], end: float,
             boundary: dict, material: dict, sph: dict) -> dict:
    return {"problem": {"name": "rz"}, "time": {"end": f"{end} us", "cfl": 0.3},
            "resolution": {"dx": f"{1.0 / n} mm"},
            "domain": {"x": [f"{x[0]} mm", f"{x[1]} mm"], "y": [f"{y[0]} mm", f"{y[1]} mm"],
                       "geometry": "rz"},
            "boundary": boundary, "sph": sph, "materials": {"gas": material},
            "regions": [{"material": "gas"}]}


@once
def noh_rz(n: int, j: int, form: str = "area") -> dict:
    """Noh (gamma 5/3) at t = 0.6 in RZ geometry (docs/method.md §9), dx = 1/n: spherical
    (j = 3; the quarter disc r < 1 of the r-z plane, z = 0 a symmetry plane, u = -x/|x|; exact
    post-shock rho = 64) or cylindrical (j = 2; a column periodic in z, 8 dx long, r < 1,
    u_r = -1; exact 16); ``form``: ``[sph] rz_form``.  Plateau: mean rho over [0.3, 0.8] r_s;
    shock: the crossing of (post + pre) / 2; L1(rho)/post over [0, 1.5 r_s]; the first two
    rows of particles (r < 2 dx) on the plateau band against the rest."""
    sph = {"alpha": 1.0, "beta": 2.0, "h_factor": 1.33, "rz_form": form}
    if j == 3:
        deck = _rz_deck(n, (0.0, 1.0), (0.0, 1.0), NOH_T,
                        {"left": "symmetry", "right": "free", "top": "free"}, GAS_53, sph)
    else:
        deck = _rz_deck(n, (0.0, 8.0 / n), (0.0, 1.0), NOH_T,
                        {"left": "periodic", "right": "periodic", "top": "free"}, GAS_53, sph)
    prob = problem_from_dict(deck)
    p = build_particles(prob)
    if j == 3:
        p.permute(np.hypot(p.x[:, 0], p.x[:, 1]) < 1.0)
        p.id[:] = np.arange(p.n)
        p.v[:] = -p.x / np.hypot(p.x[:, 0], p.x[:, 1])[:, None]
    else:
        p.v[:, 1] = -1.0
    sim = Simulation(prob, p)
    sim.run(progress=False)
    q, dx = sim.particles, prob.domain.dx
    rr = np.hypot(q.x[:, 0], q.x[:, 1]) if j == 3 else q.x[:, 1]
    rc, rho = column_profile(rr, q.rho, dx)
    rs = float(noh_shock_radius(NOH_T))
    post = noh_post_shock_density(j=j)
    exact = noh_exact(rc, NOH_T, j=j)["rho"]
    band = (rc >= 0.3 * rs) & (rc <= 0.8 * rs)
    near = rc < 2.5 * rs
    on_band = (rr >= 0.3 * rs) & (rr <= 0.8 * rs)
    axis = on_band & (q.x[:, 1] < 2.0 * dx)
    pre = float(noh_exact(np.array([rs * 1.0001]), NOH_T, j=j)["rho"][0])
    return {"plateau": float(rho[band].mean()), "post": post,
            "shock": leading_crossing(rc[near], rho[near], 0.5 * (post + pre)),
            "l1": l1_error(rc, rho, exact, 0.0, 1.5 * rs) / post,
            "axis_rows": float(q.rho[axis].mean()) if axis.any() else float("nan"),
            "off_axis": float(q.rho[on_band & ~axis].mean()),
            "energy": sim.energy_error(), "profile": (rc, rho)}


@once
def cj_rz(n: int, geometry: str = "rz", form: str = "area") -> dict:
    """A CJ detonation of the problem-1 HE lit at a point on the axis (programmed burn,
    docs/method.md §9): the quarter [0, 10 mm]^2 of the r-z plane, z = 0 a symmetry plane,
    dx = 10/n mm, to t = 1 us (front at D t = 7.53 mm), against the spherical Taylor wave
    (``reference.taylor``).  With ``geometry = "planar"`` the same deck is a line detonation,
    against the cylindrical wave.  Returns the front (P_CJ/2 crossing) error, L1(p)/P_CJ over
    [0, D t], the mean p over r < 0.3 D t (the central region at rest) against the exact one,
    and L1 of the first row of particles (r < dx)."""
    T, L = 1.0, 10.0
    bottom = "axis" if geometry == "rz" else "symmetry"
    deck = {"problem": {"name": "cj_point"}, "time": {"end": f"{T} us", "cfl": 0.3},
            "resolution": {"n": n},
            "domain": {"x": ["0 mm", f"{L} mm"], "y": ["0 mm", f"{L} mm"], "geometry": geometry},
            "boundary": {"left": "symmetry", "right": "free", "top": "free", "bottom": bottom},
            "sph": {"alpha": 1.0, "beta": 1.0, "h_factor": 1.33, "rz_form": form},
            "materials": {"he": {"from": "he-p1"}}, "regions": [{"material": "he"}],
            "detonators": [{"type": "point", "point": ["0 mm", "0 mm"], "time": "0 us"}]}
    prob = problem_from_dict(deck)
    sim = Simulation(prob)
    sim.run(progress=False)
    q, dx = sim.particles, prob.domain.dx
    j = 3 if geometry == "rz" else 2
    rr = np.hypot(q.x[:, 0], q.x[:, 1])
    rc, pc = column_profile(rr, q.p, dx)
    exact = diverging_profile(P1_CJ, rc, T, j)["p"]
    R = P1_CJ.D * T
    centre = rc < 0.3 * R
    row = q.x[:, 1] < dx
    rr1, pr1 = column_profile(rr[row], q.p[row], dx)
    return {"front_err": leading_crossing(rc, pc, 0.5 * P1_CJ.p_cj) / R - 1.0,
            "l1_p_rel": l1_error(rc, pc, exact, 0.0, R) / P1_CJ.p_cj,
            "centre": float(pc[centre].mean()), "centre_exact": float(exact[centre].mean()),
            "l1_row1": l1_error(rr1, pr1, diverging_profile(P1_CJ, rr1, T, j)["p"], 0.0, R)
            / P1_CJ.p_cj, "energy": sim.energy_error(), "profile": (rc, pc)}


@once
def sedov_rz(n: int, continuity: str = "volume", form: str = "area") -> dict:
    """Spherical Sedov (gamma 1.4, E0 = 1: E0/2 on the quarter of the r-z plane, z = 0 a
    symmetry plane) in RZ at t = 0.1, dx = 1/n, a Gaussian deposit of width 0.04 over r < 0.12,
    h = 2 dx and the volume continuity (docs/verification/rz.md: with the paper's continuity
    the first-row particles of the expanding centre are torn to the density floor).  Shock
    (half-maximum crossing; exact 0.4112), peak (exact 6), L1(rho) inside the shock."""
    L, sigma = 0.5, 0.04
    deck = _rz_deck(n, (0.0, L), (0.0, L), SEDOV_T,
                    {"left": "symmetry", "right": "free", "top": "free"},
                    {"from": "ideal-gas-1.4"},
                    {"alpha": 1.0, "beta": 2.0, "h_factor": 2.0, "continuity": continuity,
                     "rz_form": form})
    prob = problem_from_dict(deck)
    p = build_particles(prob)
    r = np.hypot(p.x[:, 0], p.x[:, 1])
    p.permute(r < L)
    p.id[:] = np.arange(p.n)
    r = np.hypot(p.x[:, 0], p.x[:, 1])
    w = np.where(r < 3 * sigma, np.exp(-(r / sigma) ** 2), 0.0)
    p.e[:] = 0.5 * w / np.sum(p.mass * w)
    sim = Simulation(prob, p)
    sim.run(progress=False)
    q = sim.particles
    rc, rho = column_profile(np.hypot(q.x[:, 0], q.x[:, 1]), q.rho, prob.domain.dx)
    rs = float(sedov_shock_radius(SEDOV_T, 1.0, j=3))
    exact = sedov_exact(rc, SEDOV_T, 1.0, j=3)["rho"]
    return {"shock": leading_crossing(rc, rho, 0.5 * (1.0 + rho.max())), "shock_exact": rs,
            "peak": float(rho.max()), "l1": l1_error(rc, rho, exact, 0.0, rs),
            "energy": sim.energy_error(), "profile": (rc, rho)}


@once
def rz_balance(n: int, form: str = "area") -> dict:
    """Conservation in RZ (docs/method.md §9): a gas column (gamma 1.4, rho = 1) periodic in z
    over [0, 1], free at r = 0.5, moving along the axis at 0.5 km/s with two hot spots,
    e = 0.1 + 2 exp(-((z - 0.4)^2 + (r - 0.1)^2) / 0.01) + exp(-((z - 0.6)^2 + (r - 0.25)^2)
    / 0.005) (no mirror symmetry in z, so the axial forces do not cancel by symmetry), to
    t = 0.1 at dx = 1/n.  Nothing acts along z from outside, so the total axial momentum and the
    total energy are constants of the exact flow; returns their relative drifts, and the mass
    (exactly constant: fixed ring masses)."""
    deck = _rz_deck(n, (0.0, 1.0), (0.0, 0.5), 0.1,
                    {"left": "periodic", "right": "periodic", "top": "free"},
                    {"from": "ideal-gas-1.4"},
                    {"alpha": 1.0, "beta": 2.0, "h_factor": 1.33, "rz_form": form})
    prob = problem_from_dict(deck)
    p = build_particles(prob)
    z, r = p.x[:, 0], p.x[:, 1]
    p.e[:] = 0.1 + 2.0 * np.exp(-((z - 0.4) ** 2 + (r - 0.1) ** 2) / 0.01) \
        + np.exp(-((z - 0.6) ** 2 + (r - 0.25) ** 2) / 0.005)
    p.v[:, 0] = 0.5
    m0, pz0 = float(p.mass.sum()), float(np.sum(p.mass * p.v[:, 0]))
    sim = Simulation(prob, p)
    sim.run(progress=False)
    q = sim.particles
    ke, ie = sim.stepper.energy()
    return {"mass": float(q.mass.sum()) / m0 - 1.0,
            "momentum_z": float(np.sum(q.mass * q.v[:, 0])) / pz0 - 1.0,
            "energy": sim.energy_error(), "kinetic": ke, "internal": ie,
            "moved": float(np.abs(q.v[:, 1]).max())}


@once
def p1_rz(n: int, rows: int = 4) -> dict:
    """Problem 1 as a cylinder of `rows` particle rows in RZ geometry, lit on the plane
    z = 0 (wall) with a rigid wall at the outer radius: the plane wave of the planar run."""
    prob = load_deck("p1", [f"resolution.n={n}", f"domain.rows={rows}",
                            "domain.geometry='rz'", "boundary.bottom='axis'",
                            "boundary.top='wall'"])
    sim = Simulation(prob)
    sim.run(progress=False)
    return {"x": sim.particles.x.copy(), "p": sim.particles.p.copy(),
            "id": sim.particles.id.copy(), "energy": sim.energy_error()}


# ----------------------------------------------------------------------------- problem 1
@once
def p1_sph(n: int, boundary: str = "wall", sets=()) -> dict:
    """Problem 1 with SPH at n particles along x (``analysis.p1.measure`` at t = 3 us)."""
    prob = load_deck("p1", [f"resolution.n={n}", f"boundary.left='{boundary}'", *sets])
    sim = Simulation(prob)
    sim.run(progress=False)

    class _Snap:
        t = sim.t
        x, p = sim.particles.x, sim.particles.p

    out = measure(_Snap, prob.domain.dx, boundary)
    out["energy"] = sim.energy_error()
    out["profile"] = profiles(_Snap, prob.domain.dx, boundary)
    return out


@once
def p1_grid(n: int, boundary: str = "wall") -> dict:
    """Problem 1 with the 1D Lagrangian code (n cells over 6 cm)."""
    prob = load_deck("p1", [f"resolution.n={n}", f"boundary.left='{boundary}'"])
    res = run_deck(prob)
    snap = res.snapshot(3.0)
    out = measure(snap, prob.domain.dx, boundary)
    out["energy"] = res.energy_error
    out["profile"] = profiles(snap, prob.domain.dx, boundary)
    return out


# ----------------------------------------------------------------------------- the 2D grid
#: the grid code's strips: held (symmetry) sides across the flow, so the flow stays 1D
GRID2D = {"run": {"code": "grid2d"}}


def _grid_strip(n: int, axis: int, deck: dict) -> dict:
    """A strip deck (``strip_deck``) for the 2D grid code with the flow along x (axis 0) or,
    transposed, along y (axis 1); the sides across the flow are symmetry planes."""
    d = copy.deepcopy(deck)
    d.update(GRID2D)
    b = d["boundary"]
    b["bottom"] = b["top"] = "symmetry"
    if axis == 1:
        b["left"], b["bottom"], b["right"], b["top"] = "symmetry", b["left"], "symmetry", \
            b["right"]
        dom = d["domain"]
        rows = dom.pop("rows")
        length = float(str(dom["x"][1]).split()[0])
        dx = length / n
        dom["x"], dom["y"] = ["0 mm", f"{rows * dx!r} mm"], dom["x"]
        d["resolution"] = {"dx": f"{dx!r} mm"}
        for r in d["regions"]:
            if "x" in r:
                r["y"] = r.pop("x")
            if "velocity" in r:
                r["velocity"] = ["0 km/s", r["velocity"][0]]
    return d


def grid_row(p: Particles, axis: int) -> tuple[np.ndarray, ...]:
    """(x, rho, u, p, e) of the zones of the first Lagrangian row along ``axis`` (the zones
    whose centre is nearest the low side across the flow), sorted along the flow."""
    other = p.x[:, 1 - axis]
    sel = other <= other.min() + 1e-9
    i = np.argsort(p.x[sel, axis])
    return tuple(a[sel][i] for a in (p.x[:, axis], p.rho, p.v[:, axis], p.p, p.e))


@once
def sod_grid2d(n: int, axis: int = 0) -> dict:
    """Sod with the 2D grid code on a strip of 4 zones across the flow (along x or y): L1 of
    rho, u, p as ``sod_grid``, the flow across it (max |v_across|) and the energy error."""
    prob = problem_from_dict(_grid_strip(n, axis, strip_deck(n=n, rows=4, regions=SOD_REGIONS,
                                                            end="0.2 us")))
    sim = Simulation(prob)
    sim.run(progress=False)
    x, rho, u, pr, _ = grid_row(sim.particles, axis)
    out = _sod_l1(x, rho, u, pr)
    out["across"] = float(np.abs(sim.particles.v[:, 1 - axis]).max())
    out["energy"] = sim.energy_error()
    out["profile"] = (x, rho, u, pr)
    return out


@once
def noh_planar_grid2d(n: int, axis: int = 0) -> dict:
    """Planar Noh (gamma 5/3, u = -1 into a wall at 0; Noh 1987, j = 1) with the 2D grid code
    at t = 0.6: the plateau density (exact 4) over [0.3, 0.8] x_s away from the wall-heating
    zones, the shock position (rho = 2.5 crossing; exact 0.2), L1(rho)/4 over [0, 1.5 x_s]."""
    deck = strip_deck(n=n, rows=4, end=f"{NOH_T} us", left="wall", right="free",
                      material=GAS_53,
                      regions=[{"material": "gas", "velocity": ["-1 km/s", "0 km/s"]}])
    sim = Simulation(problem_from_dict(_grid_strip(n, axis, deck)))
    sim.run(progress=False)
    x, rho, *_ = grid_row(sim.particles, axis)
    xs = float(noh_shock_radius(NOH_T))
    band = (x >= 0.3 * xs) & (x <= 0.8 * xs)
    exact = noh_exact(x, NOH_T, j=1)["rho"]
    return {"plateau": float(rho[band].mean()), "shock": leading_crossing(x, rho, 2.5),
            "l1": l1_error(x, rho, exact, 0.0, 1.5 * xs) / 4.0, "energy": sim.energy_error(),
            "profile": (x, rho)}


#: the rigid-wall reflection: ideal gas 1.4, rho = 1, p = 1, at 2 km/s into a wall at x = 0
WALL_U = 2.0


@once
def wall_grid2d(n: int, axis: int = 0) -> dict:
    """Reflection of a gas (ideal 1.4, rho 1, p 1) moving at -2 km/s from a rigid wall, with
    the 2D grid code, at t = 0.2 us: the reflected shock's pressure and density against the
    two-shock solution (the symmetric Riemann problem, whose star state is at rest: Toro 2009,
    §4.2) and its position."""
    from ..reference.riemann import riemann_star
    p_star, _ = riemann_star(1.0, WALL_U, 1.0, 1.0, -WALL_U, 1.0, 1.4)
    g = 1.4
    rho_star = (p_star / 1.0 + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * p_star + 1.0)
    speed = WALL_U / (rho_star - 1.0)  # the reflected shock's speed (mass balance)
    deck = strip_deck(n=n, rows=4, end="0.2 us", left="wall", right="free",
                      regions=[{"material": "gas", "energy": "2.5 kJ/g",
                                "velocity": [f"-{WALL_U} km/s", "0 km/s"]}])
    sim = Simulation(problem_from_dict(_grid_strip(n, axis, deck)))
    sim.run(progress=False)
    x, rho, u, pr, _ = grid_row(sim.particles, axis)
    xs = speed * 0.2
    band = (x >= 0.3 * xs) & (x <= 0.7 * xs)
    return {"p": float(pr[band].mean()), "p_exact": float(p_star),
            "rho": float(rho[band].mean()), "rho_exact": float(rho_star),
            "shock": leading_crossing(x, pr, 0.5 * (1.0 + p_star)), "shock_exact": xs,
            "energy": sim.energy_error(), "profile": (x, pr)}


@once
def sedov_grid2d(n: int) -> dict:
    """Cylindrical Sedov as ``sedov_sph`` (the same quarter disc and deposit) with the 2D grid
    code: shock radius and peak from the shell means, L1(rho) inside the shock, the outermost
    shocked zone (rho > 3) along the axes and the diagonal (the mesh's imprint), energy."""
    prob, sim = _sedov_quarter(n, {}, GRID2D)
    q = sim.particles
    rc, rho = radial_profile(q, q.rho, prob.domain.dx)
    rs = float(sedov_shock_radius(SEDOV_T, 1.0))
    exact = sedov_exact(rc, SEDOV_T, 1.0)["rho"]
    rq = np.hypot(q.x[:, 0], q.x[:, 1])
    ang = np.degrees(np.arctan2(q.x[:, 1], q.x[:, 0]))
    hit = q.rho > 3.0
    axis = float(rq[hit & ((ang < 5.0) | (ang > 85.0))].max())
    diag = float(rq[hit & (np.abs(ang - 45.0) < 5.0)].max())
    return {"shock": leading_crossing(rc, rho, 0.5 * (1.0 + rho.max())),
            "peak": float(rho.max()), "l1": l1_error(rc, rho, exact, 0.0, rs),
            "axis": axis, "diagonal": diag, "energy": sim.energy_error(), "profile": (rc, rho)}


@once
def noh_cylindrical_grid2d(n: int) -> dict:
    """Cylindrical Noh on the Cartesian mesh of the 2D grid code (the quarter disc of
    ``noh_sph``, node velocities -r/|r|): the time at which the mesh tangles, or the plateau
    if it reaches t = 0.6 (a measurement: docs/grid2d.md §4)."""
    prob, p = quarter_disc_problem(n, 1.0, NOH_T, GAS_53, {}, GRID2D)
    r = np.hypot(p.x[:, 0], p.x[:, 1])
    p.v[:] = -p.x / r[:, None]
    sim = Simulation(prob, p)
    try:
        sim.run(progress=False)
    except InstabilityError:
        return {"tangled_at": sim.t, "plateau": float("nan")}
    rc, rho = radial_profile(sim.particles, sim.particles.rho, prob.domain.dx)
    rs = float(noh_shock_radius(NOH_T))
    band = (rc >= 0.3 * rs) & (rc <= 0.8 * rs)
    return {"tangled_at": float("nan"), "plateau": float(rho[band].mean())}


@once
def p1_grid2d(n: int, rows: int = 4) -> dict:
    """Problem 1 as a strip of ``rows`` zones (symmetry planes across) with the 2D grid code,
    measured as ``p1_grid`` (``analysis.p1.measure`` on the first row of zones, t = 3 us)."""
    prob = load_deck("p1", [f"resolution.n={n}", "boundary.left='wall'",
                            "run.code='grid2d'", "boundary.bottom='symmetry'",
                            "boundary.top='symmetry'"])
    sim = Simulation(prob)
    sim.run(progress=False)
    xr, _, _, pr, _ = grid_row(sim.particles, 0)

    class _Row:
        t = sim.t
        x = np.column_stack([xr, np.zeros_like(xr)])
        p = pr

    out = measure(_Row, prob.domain.dx, "wall")
    out["energy"] = sim.energy_error()
    out["profile"] = profiles(_Row, prob.domain.dx, "wall")
    return out


# ----------------------------------------------------------------------------- problem 2
@once
def p2_xstar(U: float, n: int, material: str = "lx17-ig1997", code: str = "sph",
             d_cj: float = 7.58, sets: tuple[str, ...] = ()) -> dict:
    """Run distance of problem 2 for screen velocity U with SPH, the 1D grid code or the 2D
    grid code on the strip (``code = "grid2d"``, symmetry planes across it) (same deck, same
    EOS and kinetics modules): x*, t* (``analysis.popplot``).  The front is read after every
    step of each code (``FrontRecorder``), so x* does not depend on an output interval; SPH
    stops once the detonation is steady (``steady_stop``, asked every 0.02 us), the grid code
    once its front is 2 mm from the strip's end.  ``sets``: further deck overrides
    (``key=value``).  ``wall_reflections``: the SPH particles mirrored back across the
    strip's walls (``boundaries.reflect``; the strip's 2D mode,
    docs/verification/p2_sph_vs_grid.md §11).  ``samples``: the front readings."""
    st = al_screen_state(U)
    prob = load_deck("p2", [
        f"resolution.n={n}", f"materials.he.from='{material}'", "output.every='0.02 us'",
        f"regions.0.density='{st['density']} g/cm3'", f"regions.0.energy='{st['energy']} kJ/g'",
        f"regions.0.velocity=['{U} km/s', '0 km/s']", "time.end='8 us'",
        *(["run.code='grid2d'", "boundary.bottom='symmetry'", "boundary.top='symmetry'"]
          if code == "grid2d" else []), *sets])
    reflections = 0
    if code == "grid":
        g, rec = grid_front(prob)
        energy = g.energy_error()
    else:
        rec = FrontRecorder(prob.domain.dx)
        res = Simulation(prob).run(None, progress=False, monitor=rec,
                                   stop_when=steady_stop(d_cj, prob.domain.dx))
        energy = res.energy_error
        reflections = int(res.manifest.get("wall_reflections", 0))
    t, x = rec.trajectory()
    rd = run_distance(t, x, P2_INTERFACE, d_cj)
    return {"xstar": rd.xstar, "tstar": rd.tstar, "energy": energy,
            "wall_reflections": reflections, "samples": int(t.size)}


#: the folder of a verify report in which its problem-2 runs are kept (``p2_run``)
P2_RUNS = "p2_runs"


def p2_run(folder, U: float, n: int, material: str, code: str) -> dict:
    """``p2_xstar(U, n, material, code)`` kept in ``folder`` as one JSON file with the detsph
    version and source (``jit.source_digest``) that computed it: a verify run again, or one
    killed and started again, reuses every run the same code has finished, and a change to
    the code runs them all again.  A run that went unstable is kept as
    ``{"unstable": message}`` (the same deck would fail the same way)."""
    path = Path(folder) / f"{material}_{code}_U{U:g}_n{n}.json"
    try:
        rec = json.loads(path.read_text())
        if same_code(rec):
            return rec["result"]
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        pass
    try:
        result = p2_xstar(U, n, material=material, code=code)
    except InstabilityError as exc:
        result = {"unstable": str(exc)}
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".tmp{os.getpid()}")
    tmp.write_text(json.dumps({**code_stamp(), "U": U, "n": n, "material": material, "code": code,
                               "result": result}, indent=1))
    tmp.replace(path)  # atomic: a killed verify leaves no half-written record
    return result


def p2_tasks(folder, lv: dict) -> list[Task]:
    """The problem-2 runs of a verify level as independent tasks, the longest first: finest
    resolution first, SPH before the grid code, the slowest screen first (the longest run to
    x*), the kinetics alternating.  With ``--jobs N`` the last runs to finish are then short
    ones (no process idles behind an hour-long run), and a verify stopped part-way (they are
    hours at ``full``) has kept its costliest runs for the next start."""
    runs = [(U, n, material, code) for n in sorted(lv["p2_ns"], reverse=True)
            for code in ("sph", "grid") for U in sorted(lv["p2"])
            for _, material in lv["p2_kinetics"]]
    return [Task(f"p2 {m} {c} U={U:g} n={n}", p2_run, (str(folder), U, n, m, c))
            for U, n, m, c in runs]


# ----------------------------------------------------------------------------- EOS
def eos_checks() -> list[tuple[str, float, float, float, str]]:
    """(name, value, reference, relative tolerance, source) of EOS facts: the paper's Al
    Hugoniot (docs/method.md §5) and the CJ states of the products JWLs (docs/method.md §8)."""
    out = []
    al = materials.get("al-paper")
    pfun, _ = eos_functions(al)
    for U, ref in ((1.0, 6.735), (2.0, 8.082)):
        out.append((f"Al Hugoniot D at U = {U:g} km/s (km/s)",
                    shock_state(pfun, al.rho0, U).D, ref, 0.005, "paper (docs/method.md §5)"))
    for name, e0, (pcj, dcj), tol in (("lx17-products", 6.9, (27.0, 7.58), 0.01),
                                      ("petn-products", 8.6, (22.0, 7.46), 0.03),
                                      ("lx10-products", 10.4, (37.5, 8.82), 0.03)):
        m = materials.get(name)
        pf, cf = eos_functions(m)
        cj = cj_state(pf, cf, m.rho0, e0 / m.rho0)
        out.append((f"{name} CJ pressure (GPa)", cj.p, pcj, tol, "docs/method.md §8"))
        out.append((f"{name} CJ speed (km/s)", cj.D, dcj, tol, "docs/method.md §8"))
    return out


# ----------------------------------------------------------------------------- detsph verify
LEVELS = {
    "quick": {"sod": (100, 200), "noh": (40, 60), "sedov": (40, 60), "p1": (300,),
              "p1_grid": (600,), "sod_grid": (100, 200), "p2": (1.0,), "p2_n": 600,
              "p2_ns": (600,), "p2_bound": 0.15, "p2_kinetics": (("I&G LX-17", "lx17-ig1997"),),
              "rz_noh": (40, 80), "rz_cj": (80,),
              "g2_sod": (100, 200), "g2_noh": (100,), "g2_sedov": (50, 100), "g2_p1": (300,),
              "g2_nohc": (50,)},
    "full": {"sod": (100, 200, 400), "noh": (40, 60, 80), "sedov": (40, 60, 80),
             "p1": (300, 1500, 3000), "p1_grid": (300, 600), "sod_grid": (100, 200, 400),
             "p2": (0.72, 0.85, 1.0, 1.15, 1.35), "p2_n": 3000,
             "p2_ns": (1500, 3000, 6000), "p2_bound": 0.05,
             "p2_kinetics": (("I&G LX-17", "lx17-ig1997"), ("MK-R TATB", "tatb-mk")),
             "rz_noh": (40, 80, 160), "rz_cj": (100, 200),
             "g2_sod": (100, 200, 400), "g2_noh": (100, 200, 400), "g2_sedov": (50, 100, 200),
             "g2_p1": (300, 600, 1500), "g2_nohc": (50, 100, 200)},
}


def _order(errs: list[float], ns: list[int]) -> list[float]:
    return [float(np.log(errs[k] / errs[k + 1]) / np.log(ns[k + 1] / ns[k]))
            for k in range(len(ns) - 1)]


def run_verify(out, level: str = "quick", progress=print,
               executor: Executor | None = None) -> list[dict]:
    """Run the verification suite; write ``out/report.md``, ``out/checks.csv`` and figures.

    Every check names its reference and source; its bound is the acceptance threshold.  The
    problem-2 runs, the bulk of ``full``'s hours, go first, to ``executor`` (``--jobs N``
    processes or a Dask cluster; default: this process), and are kept in ``out/p2_runs``
    (``p2_run``): a verify started again reuses the runs the same code has finished."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    lv = LEVELS[level]
    checks: list[dict] = []
    figs: list[str] = []
    t_start = time.perf_counter()
    tasks = p2_tasks(out / P2_RUNS, lv)
    p2 = dict(zip([t.args[1:] for t in tasks], (executor or Executor()).run(tasks), strict=True))

    measurements: list[dict] = []

    def check(group, name, value, bound, ok, reference, source):
        checks.append({"group": group, "check": name, "value": value, "bound": bound,
                       "pass": bool(ok), "reference": reference, "source": source})
        progress(f"  [{'pass' if ok else 'FAIL'}] {group}: {name} = {value:.5g} ({bound})")

    def measure(group, name, value, note, reference, source):
        """A figure reported without an acceptance bound (not counted as a check)."""
        measurements.append({"group": group, "measurement": name, "value": value,
                             "note": note, "reference": reference, "source": source})
        progress(f"  [measured] {group}: {name} = {value:.5g} ({note})")

    # Sod, SPH and grid
    sod_src = "exact Riemann solver (Toro 2009, ch. 4); Sod 1978"
    curves = {}
    for code, fn, key in (("SPH", sod_sph, "sod"), ("grid", sod_grid, "sod_grid")):
        ns = list(lv[key])
        res = {n: fn(n) for n in ns}
        for q in ("rho", "u", "p"):
            errs = [res[n][q] for n in ns]
            orders = _order(errs, ns)
            check(f"Sod ({code})", f"L1({q}) at n = {ns[-1]}", errs[-1], "< 0.015",
                  errs[-1] < 0.015, "exact Riemann solution", sod_src)
            check(f"Sod ({code})", f"observed order of L1({q}), n = {ns[0]}..{ns[-1]}",
                  min(orders), "> 0 (errors fall)", min(orders) > 0, "exact Riemann solution",
                  sod_src)
        curves[code] = res[ns[-1]]["profile"]
    x = np.linspace(0, 1, 1000)
    ex = sod_exact(x, 0.2)
    figs.append(verification_figure(
        out / "sod.png", "Sod, t = 0.2", "x", ("rho", "u", "p"),
        {k: (v[0], v[1:]) for k, v in curves.items()}, (x, ex[:3])))

    # Noh and Sedov (2D, cylindrical)
    for n in lv["noh"]:
        r = noh_sph(n)
        check("Noh 2D (SPH)", f"post-shock density, n = {n}", r["plateau"], "> 11 (exact 16)",
              11 < r["plateau"] < 16.5, "rho = 16", "Noh, J. Comput. Phys. 72 (1987) 78")
        check("Noh 2D (SPH)", f"shock radius, n = {n}", r["shock"], "within 0.03 of 0.2",
              abs(r["shock"] - 0.2) < 0.03, "r_s = t/3", "Noh 1987")
        check("Noh 2D (SPH)", f"L1(rho)/16 over [0, 1.5 r_s], n = {n}", r["l1"], "< 0.3",
              r["l1"] < 0.3, "exact Noh profile", "Noh 1987")
    for n in lv["sedov"]:
        r = sedov_sph(n)
        rs = float(sedov_shock_radius(SEDOV_T, 1.0))
        check("Sedov 2D (SPH)", f"shock radius, n = {n}", r["shock"],
              f"within 2 % of {rs:.4f}", abs(r["shock"] / rs - 1) < 0.02,
              "Sedov-Taylor similarity solution", "Kamm & Timmes, LA-UR-07-2849 (2007)")
        check("Sedov 2D (SPH)", f"L1(rho) inside the shock, n = {n}", r["l1"], "< 0.2",
              r["l1"] < 0.2, "Sedov-Taylor similarity solution", "Kamm & Timmes 2007")

    _rz_block(lv, check, measure)
    _grid2d_block(lv, check, measure)

    # problem 1, SPH and grid
    cj_src = "CJ state + Taylor wave (docs/method.md §7, from the paper's CJ state)"
    pcurves = {}
    for code, fn, key in (("SPH", p1_sph, "p1"), ("grid", p1_grid, "p1_grid")):
        ns = list(lv[key])
        res = {n: fn(n) for n in ns}
        for n in ns:
            m = res[n]
            check(f"P1 wall ({code})", f"front (P_CJ/2) error, n = {n}", m["front_half_err"],
                  "|.| < 1 %", abs(m["front_half_err"]) < 0.01, "D t", cj_src)
            check(f"P1 wall ({code})", f"wall plateau error, n = {n}", m["plateau_err"],
                  "|.| < 2 %", abs(m["plateau_err"]) < 0.02, "8.0685 GPa", cj_src)
            check(f"P1 wall ({code})", f"L1(p)/P_CJ, n = {n}", m["l1_p_rel"], "< 3 %",
                  m["l1_p_rel"] < 0.03, "exact profile", cj_src)
        if len(ns) > 1:
            orders = _order([res[n]["l1_p"] for n in ns], ns)
            measure(f"P1 wall ({code})", f"observed order of L1(p), n = {ns[0]}..{ns[-1]}",
                    min(orders), "no bound: with instant release the error is partly "
                    "self-similar (docs/method.md §3.4)", "exact profile", cj_src)
        pcurves[code] = res[ns[-1]]["profile"]
    m = p1_sph(lv["p1"][-1], "free", ("sph.variable_h=true",))
    check("P1 free surface (SPH, variable h)", f"p at x = 0, n = {lv['p1'][-1]}",
          m["p_surface_err"], "|.| < 5 %", abs(m["p_surface_err"]) < 0.05, "1.0237 GPa", cj_src)
    x = np.linspace(0, P1_CJ.D * 3.0 * 1.1, 2000)
    figs.append(verification_figure(
        out / "p1.png", "Problem 1, t = 3 us (wall)", "x (mm)", ("p (GPa)",),
        {k: (v[0], (v[1],)) for k, v in pcurves.items()},
        (x, (P1_CJ.profile(x, 3.0, "wall")["p"],))))

    # EOS facts
    for name, val, ref, tol, src in eos_checks():
        check("EOS", name, val, f"within {tol:.1%} of {ref:g}", abs(val / ref - 1) < tol,
              f"{ref:g}", src)
    _p2_block(lv, check, measure, p2)
    wall = time.perf_counter() - t_start
    with (out / "checks.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(checks[0]))
        w.writeheader()
        w.writerows(checks)
    with (out / "measurements.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["group", "measurement", "value", "note", "reference",
                                          "source"])
        w.writeheader()
        w.writerows(measurements)
    _report(out, level, checks, measurements, figs, wall)
    return checks


def _rz_block(lv, check, measure) -> None:
    """RZ geometry (docs/method.md §9): Noh spherical and cylindrical with their observed
    orders, the point detonation against the spherical Taylor wave."""
    noh_src = "Noh, J. Comput. Phys. 72 (1987) 78"
    for j, label in ((3, "spherical"), (2, "cylindrical")):
        ns = list(lv["rz_noh"])
        res = {n: noh_rz(n, j) for n in ns}
        post = res[ns[0]]["post"]
        group = f"Noh RZ {label} (SPH)"
        b = res[ns[-1]]
        check(group, f"post-shock density, n = {ns[-1]}", b["plateau"],
              f"> {0.75 if j == 3 else 0.95:g} of {post:g}",
              b["plateau"] > (0.75 if j == 3 else 0.95) * post, f"rho = {post:g}", noh_src)
        check(group, f"shock radius, n = {ns[-1]}", b["shock"], "within 0.015 of 0.2",
              abs(b["shock"] - 0.2) < 0.015, "r_s = t/3", noh_src)
        orders = _order([res[n]["l1"] for n in ns], ns)
        check(group, f"observed order of L1(rho), n = {ns[0]}..{ns[-1]}", min(orders),
              "> 0.5", min(orders) > 0.5, "exact Noh profile", noh_src)
        for n in ns:
            measure(group, f"energy error, n = {n}", res[n]["energy"],
                    "the area-weighted form conserves energy to its truncation error",
                    "conservation", "docs/method.md §9")
        if j == 3:
            check(group, f"axis rows / the rest on the plateau, n = {ns[-1]}",
                  b["axis_rows"] / b["off_axis"], "within 20 % of 1",
                  abs(b["axis_rows"] / b["off_axis"] - 1) < 0.2, "no axis collapse",
                  "docs/method.md §9")
    tw_src = "Taylor, Proc. R. Soc. A 200 (1950) 235 (reference.taylor)"
    for n in lv["rz_cj"]:
        r = cj_rz(n)
        group = "Point detonation RZ (SPH)"
        check(group, f"front (P_CJ/2) error, n = {n}", r["front_err"], "|.| < 1.5 %",
              abs(r["front_err"]) < 0.015, "D t", tw_src)
        check(group, f"L1(p)/P_CJ, n = {n}", r["l1_p_rel"], "< 1.5 %", r["l1_p_rel"] < 0.015,
              "spherical Taylor wave", tw_src)
        check(group, f"central pressure, n = {n}", r["centre"],
              f"within 2 % of {r['centre_exact']:.4g}",
              abs(r["centre"] / r["centre_exact"] - 1) < 0.02, "spherical Taylor wave", tw_src)


def _grid2d_block(lv, check, measure) -> None:
    """The 2D Lagrangian grid code (docs/grid2d.md): Sod along x and y with observed orders,
    planar Noh, the rigid-wall reflection, cylindrical Sedov on the Cartesian mesh, problem 1
    as a strip beside the 1D code; the cylindrical Noh on the Cartesian mesh as a measurement."""
    sod_src = "exact Riemann solver (Toro 2009, ch. 4); Sod 1978"
    ns = list(lv["g2_sod"])
    res = {n: sod_grid2d(n, 0) for n in ns}
    for q in ("rho", "u", "p"):
        check("Sod (grid2d)", f"L1({q}) at n = {ns[-1]}", res[ns[-1]][q], "< 0.015",
              res[ns[-1]][q] < 0.015, "exact Riemann solution", sod_src)
        order = min(_order([res[n][q] for n in ns], ns))
        check("Sod (grid2d)", f"observed order of L1({q}), n = {ns[0]}..{ns[-1]}", order,
              "> 0.8", order > 0.8, "exact Riemann solution", sod_src)
    along_y = sod_grid2d(ns[0], 1)
    dev = max(abs(along_y[q] / res[ns[0]][q] - 1) for q in ("rho", "u", "p"))
    check("Sod (grid2d)", f"along y against along x, n = {ns[0]}", dev, "< 1e-9", dev < 1e-9,
          "the mesh's symmetry under x <-> y", "docs/grid2d.md")
    noh_src = "Noh, J. Comput. Phys. 72 (1987) 78"
    if len(lv["g2_noh"]) > 1:
        ns = list(lv["g2_noh"])
        orders = _order([noh_planar_grid2d(n, 0)["l1"] for n in ns], ns)
        check("Noh planar (grid2d)", f"observed order of L1(rho), n = {ns[0]}..{ns[-1]}",
              min(orders), "> 0.8", min(orders) > 0.8, "exact Noh profile", noh_src)
    for n in lv["g2_noh"]:
        r = noh_planar_grid2d(n, 0)
        check("Noh planar (grid2d)", f"post-shock density, n = {n}", r["plateau"],
              "within 0.5 % of 4", abs(r["plateau"] / 4 - 1) < 0.005, "rho = 4", noh_src)
        check("Noh planar (grid2d)", f"energy error, n = {n}", abs(r["energy"]), "< 1e-12",
              abs(r["energy"]) < 1e-12, "total energy conserved", "docs/grid2d.md §2")
    r = wall_grid2d(lv["g2_noh"][0])
    check("Wall reflection (grid2d)", "reflected-shock pressure", r["p"],
          f"within 0.5 % of {r['p_exact']:.5g}", abs(r["p"] / r["p_exact"] - 1) < 0.005,
          "two-shock solution", "Toro 2009, §4.2")
    rs = float(sedov_shock_radius(SEDOV_T, 1.0))
    ns = list(lv["g2_sedov"])
    sed = {n: sedov_grid2d(n) for n in ns}
    for n in ns:
        check("Sedov 2D (grid2d)", f"shock radius, n = {n}", sed[n]["shock"],
              f"within 2 % of {rs:.4f}", abs(sed[n]["shock"] / rs - 1) < 0.02,
              "Sedov-Taylor similarity solution", "Kamm & Timmes, LA-UR-07-2849 (2007)")
        check("Sedov 2D (grid2d)", f"front on the axes / on the diagonal, n = {n}",
              sed[n]["axis"] / sed[n]["diagonal"], "within 2 % of 1",
              abs(sed[n]["axis"] / sed[n]["diagonal"] - 1) < 0.02, "a cylindrical blast",
              "docs/grid2d.md §4")
        check("Sedov 2D (grid2d)", f"L1(rho) inside the shock, n = {n}", sed[n]["l1"],
              "< 0.07", sed[n]["l1"] < 0.07, "Sedov-Taylor similarity solution",
              "Kamm & Timmes 2007")
    orders = _order([sed[n]["l1"] for n in ns], ns)
    measure("Sedov 2D (grid2d)", f"observed order of L1(rho), n = {ns[0]}..{ns[-1]}",
            min(orders), "no bound: measured 0.95 then -0.34 (n = 50, 100, 200): the peak "
            "sharpens while the error inside it does not fall (docs/grid2d.md §4)",
            "Sedov-Taylor similarity solution", "Kamm & Timmes 2007")
    cj_src = "CJ state + Taylor wave (docs/method.md §7, from the paper's CJ state)"
    for n in lv["g2_p1"]:
        m, g = p1_grid2d(n), p1_grid(n)
        check("P1 wall (grid2d)", f"L1(p)/P_CJ, n = {n}", m["l1_p_rel"], "< 3 %",
              m["l1_p_rel"] < 0.03, "exact profile", cj_src)
        check("P1 wall (grid2d)", f"L1(p) against the 1D grid code's, n = {n}",
              m["l1_p"] / g["l1_p"], "within 15 % of 1", abs(m["l1_p"] / g["l1_p"] - 1) < 0.15,
              "the 1D grid code (reference.lagrange1d)", cj_src)
    for n in lv["g2_nohc"]:
        r = noh_cylindrical_grid2d(n)
        measure("Noh cylindrical on the Cartesian mesh (grid2d)", f"plateau, n = {n}",
                r["plateau"], "exact 16; NaN: the mesh tangled at t = "
                f"{r['tangled_at']:.3g} us (a pure Lagrangian Cartesian mesh)", "rho = 16",
                noh_src)


def _p2_block(lv, check, measure, runs: dict) -> None:
    """Problem 2, SPH against the 1D grid code (same deck, EOS and kinetics): x* at each
    screen velocity and resolution (``runs``: ``p2_run``'s results by (U, n, material,
    code)); the ratio checked at the level's n (``p2_n``), and with three resolutions the
    convergence of each code and of their difference checked and its observed order
    measured."""
    grid_src = "1D Lagrangian code, same EOS and kinetics"
    ns = list(lv["p2_ns"])
    bound = lv["p2_bound"]
    for label, material in lv["p2_kinetics"]:
        group = f"P2 SPH vs grid ({label})"
        for U in lv["p2"]:
            xs: dict[str, dict[int, float]] = {"sph": {}, "grid": {}}
            for n in ns:
                for code in ("sph", "grid"):
                    r = runs[(U, n, material, code)]
                    if "unstable" in r:  # a failed run is a failed check
                        check(group, f"{code} run at U = {U:g} km/s, n = {n}", float("nan"),
                              f"completes ({r['unstable']})", False, "-", "-")
                    xs[code][n] = r.get("xstar", float("nan"))
                    if r.get("wall_reflections"):
                        measure(group, f"SPH particles mirrored back at the walls, U = {U:g} "
                                f"km/s, n = {n}", float(r["wall_reflections"]),
                                "the strip's 2D mode (docs/verification/p2_sph_vs_grid.md "
                                "§11)", "-", "-")
            n0 = lv["p2_n"]
            ratio = xs["sph"][n0] / xs["grid"][n0]
            check(group, f"x* SPH / x* grid at U = {U:g} km/s, n = {n0}", ratio,
                  f"within {bound:.0%}", abs(ratio - 1) < bound,
                  f"grid x* = {xs['grid'][n0]:.3f} mm", grid_src)
            if len(ns) < 3:
                continue
            for code in ("sph", "grid"):
                d1 = abs(xs[code][ns[1]] - xs[code][ns[0]])
                d2 = abs(xs[code][ns[2]] - xs[code][ns[1]])
                check(group, f"{code} x* converges at U = {U:g} km/s, n = {ns[0]}..{ns[-1]}",
                      d2 / d1 if d1 > 0 else float("nan"),
                      "< 1 (|x*(4n) - x*(2n)| / |x*(2n) - x*(n)|)", d2 < d1,
                      "its own finer runs", grid_src)
                if d1 > 0 and d2 > 0:
                    measure(group, f"observed order of {code} x* at U = {U:g} km/s",
                            float(np.log(d1 / d2) / np.log(ns[2] / ns[1])),
                            f"x* = {', '.join(f'{xs[code][n]:.3f}' for n in ns)} mm at "
                            f"n = {', '.join(map(str, ns))}", "its own finer runs", grid_src)
            gaps = [abs(xs["sph"][n] - xs["grid"][n]) for n in ns]
            check(group, f"|x* SPH - x* grid| falls with n at U = {U:g} km/s", gaps[-1] / gaps[0]
                  if gaps[0] > 0 else float("nan"), f"< 1 (n = {ns[-1]} against n = {ns[0]})",
                  gaps[-1] < gaps[0], "1D grid code", grid_src)


def _report(out, level, checks, measurements, figs, wall) -> None:
    npass = sum(c["pass"] for c in checks)
    lines = [f"# detsph verification report ({level})", "",
             f"detsph {__version__}; {npass} of {len(checks)} checks pass; wall time "
             f"{wall:.0f} s.", "",
             "Every check compares detsph with a reference independent of the code; the bound "
             "is the acceptance threshold.", "",
             "| group | check | value | bound | result | reference | source |",
             "|---|---|---|---|---|---|---|"]
    for c in checks:
        lines.append(f"| {c['group']} | {c['check']} | {c['value']:.5g} | {c['bound']} | "
                     f"{'pass' if c['pass'] else '**FAIL**'} | {c['reference']} | "
                     f"{c['source']} |")
    if measurements:
        lines += ["", "## Measurements (reported, not checks)", "",
                  "Figures the report states without an acceptance bound; they are not counted "
                  "among the checks.", "",
                  "| group | measurement | value | note | reference | source |",
                  "|---|---|---|---|---|---|"]
        for m in measurements:
            lines.append(f"| {m['group']} | {m['measurement']} | {m['value']:.5g} | "
                         f"{m['note']} | {m['reference']} | {m['source']} |")
    lines.append("")
    for f in figs:
        lines.append(f"![{f}]({f})")
    (out / "report.md").write_text("\n".join(lines) + "\n")
