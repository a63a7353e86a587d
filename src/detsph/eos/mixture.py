"""Mixture EOS P(rho, E, W) of a reacting explosive (docs/method.md §5).

A particle of density rho, specific energy e and reactant mass fraction W is a mixture of
reactant (mass W) and products (mass 1 - W) with additive volumes and energies,

    v = W v_r + (1 - W) v_p,      e = W e_r + (1 - W) e_p,

in pressure and temperature equilibrium,

    P_r(v_r, e_r) = P_p(v_p, e_p),      T_r(v_r, e_r) = T_p(v_p, e_p).

The unknowns are the reactant volume fraction phi = W v_r / v in (0, 1) and e_r; a guarded
Newton iteration (finite-difference Jacobian, steps kept inside the admissible box, halved
while the residual grows) solves them, warm-started from the particle's last solution.  Pure
phases are taken directly when W > 1 - 1e-4 or W < 1e-4.  The sound speed is Wood's,
1/(rho c^2) = phi/(rho_r c_r^2) + (1 - phi)/(rho_p c_p^2).

Energies follow the burn-source convention: e of the products includes the released heat
Q (1 - W) (``detsph.eos.jwl``), so a reactor at fixed volume that burns to W = 0 ends on the
products EOS at e = e_initial + Q.

A solve never returns NaN: when Newton fails, the last good phase split (or, without one,
equal specific volumes and energies) gives a finite pressure, and the failure is counted.

Parameter vector (``NPAR_MIX``): [kind_r, kind_p, reactant vector (NPAR), products vector].
"""

from __future__ import annotations

import math

from ..jit import njit
from .dispatch import NPAR, pressure_temperature, state

NPAR_MIX = 2 + 2 * NPAR
#: layout of the parameter vector: the two phases' EOS kinds, then their vectors
KIND_R, KIND_P, REACTANT, PRODUCTS = 0, 1, 2, 2 + NPAR
#: pure-phase thresholds on W
W_PURE = 1e-4
#: residual scales: pressure (GPa) and temperature (K)
_PS = 1.0
_TS = 100.0
_MAXIT = 40


@njit(inline="always")
def _phases(par):
    k_r = int(par[KIND_R])
    k_p = int(par[KIND_P])
    return k_r, par[REACTANT:REACTANT + NPAR], k_p, par[PRODUCTS:PRODUCTS + NPAR]


@njit
def _residual(par, rho, e, W, phi, er):
    """(P_r - P_p)/_PS, (T_r - T_p)/_TS, P_r, P_p at a trial split (no sound speeds: the
    Newton iteration does not need them, ``_speeds`` gives them at the solution)."""
    k_r, pr_, k_p, pp_ = _phases(par)
    rho_r = W * rho / phi
    rho_p = (1.0 - W) * rho / (1.0 - phi)
    ep = (e - W * er) / (1.0 - W)
    p_r, t_r = pressure_temperature(k_r, pr_, rho_r, er)
    p_p, t_p = pressure_temperature(k_p, pp_, rho_p, ep)
    return (p_r - p_p) / _PS, (t_r - t_p) / _TS, p_r, p_p


@njit
def _speeds(par, rho, e, W, phi, er):
    """The phases' sound speeds (c_r, c_p) at a split."""
    k_r, pr_, k_p, pp_ = _phases(par)
    _, c_r = state(k_r, pr_, -1e30, W * rho / phi, er)
    _, c_p = state(k_p, pp_, -1e30, (1.0 - W) * rho / (1.0 - phi), (e - W * er) / (1.0 - W))
    return c_r, c_p


@njit
def _wood(rho, phi, W, p_r, c_r, c_p):
    rho_r = W * rho / phi
    rho_p = (1.0 - W) * rho / (1.0 - phi)
    inv = phi / (rho_r * c_r * c_r) + (1.0 - phi) / (rho_p * c_p * c_p)
    return math.sqrt(1.0 / (rho * inv))


@njit(inline="always")
def is_mixed(W):
    """Whether reaction progress W is a mixed state, which ``solve`` hands to the equilibrium
    solve from its warm start (``solve_mixed``); outside it a phase is pure, and its state is
    a function of (rho, e) alone."""
    return W > W_PURE and W < 1.0 - W_PURE


@njit(inline="always")
def solve(par, pmin, rho, e, W, phi0, er0):
    """Mixture state: (p, c, phi, e_r, ok).  phi0, er0: warm start (phi0 outside (0, 1):
    none).  A pure phase is evaluated in place (inlined into the caller's loop: most
    particles of a reacting explosive are unreacted or burnt); a mixed particle calls the
    equilibrium solve, ``solve_mixed``."""
    if W >= 1.0 - W_PURE:
        p, c = state(int(par[KIND_R]), par[REACTANT:REACTANT + NPAR], pmin, rho, e)
        return p, c, 1.0, e, True
    if W <= W_PURE:
        p, c = state(int(par[KIND_P]), par[PRODUCTS:PRODUCTS + NPAR], pmin, rho, e)
        return p, c, 0.0, er0 if math.isfinite(er0) else e, True
    return solve_mixed(par, pmin, rho, e, W, phi0, er0)


@njit
def solve_mixed(par, pmin, rho, e, W, phi0, er0):
    """``solve`` for W_PURE < W < 1 - W_PURE: the guarded Newton iteration of the module
    docstring."""
    phi = phi0 if (phi0 > 0.0 and phi0 < 1.0) else W
    er = er0 if math.isfinite(er0) else e
    if phi0 >= 1.0:
        phi = 1.0 - 0.5 * (1.0 - W)  # coming from pure reactant
    ok = False
    f1, f2, p_r, _ = _residual(par, rho, e, W, phi, er)
    norm = math.hypot(f1, f2)
    for _ in range(_MAXIT):
        if not math.isfinite(norm):
            break
        if abs(f1) < 1e-9 * (1.0 + abs(p_r)) and abs(f2) < 1e-8:
            ok = True
            break
        # finite-difference Jacobian in (phi, er)
        dphi = 1e-7 * min(phi, 1.0 - phi)
        der = 1e-7 * (1.0 + abs(er))
        a1, a2, _, _ = _residual(par, rho, e, W, phi + dphi, er)
        b1, b2, _, _ = _residual(par, rho, e, W, phi, er + der)
        j11 = (a1 - f1) / dphi
        j21 = (a2 - f2) / dphi
        j12 = (b1 - f1) / der
        j22 = (b2 - f2) / der
        det = j11 * j22 - j12 * j21
        if det == 0.0 or not math.isfinite(det):
            break
        sphi = -(f1 * j22 - f2 * j12) / det
        ser = -(j11 * f2 - j21 * f1) / det
        # stay inside 0 < phi < 1 (shrink towards the bound by at most 90 %)
        lam = 1.0
        if phi + sphi <= 0.0:
            lam = min(lam, 0.9 * phi / -sphi)
        if phi + sphi >= 1.0:
            lam = min(lam, 0.9 * (1.0 - phi) / sphi)
        moved = False
        for _half in range(30):
            nphi = phi + lam * sphi
            ner = er + lam * ser
            g1, g2, q_r, _ = _residual(par, rho, e, W, nphi, ner)
            gn = math.hypot(g1, g2)
            if math.isfinite(gn) and gn < norm:
                phi, er, f1, f2, norm = nphi, ner, g1, g2, gn
                p_r = q_r
                moved = True
                break
            lam *= 0.5
        if not moved:
            ok = abs(f1) < 1e-6 * (1.0 + abs(p_r)) and abs(f2) < 1e-5
            break
    if ok and math.isfinite(p_r):
        c_r, c_p = _speeds(par, rho, e, W, phi, er)
        if math.isfinite(c_r) and math.isfinite(c_p):
            return max(p_r, pmin), _wood(rho, phi, W, p_r, c_r, c_p), phi, er, True
    # fallback: the warm start if it is admissible, else equal specific volumes and energies
    if phi0 > 0.0 and phi0 < 1.0 and math.isfinite(er0):
        g1, g2, q_r, q_p = _residual(par, rho, e, W, phi0, er0)
        qc_r, qc_p = _speeds(par, rho, e, W, phi0, er0)
        if math.isfinite(q_r) and math.isfinite(q_p):
            p = max(phi0 * q_r + (1.0 - phi0) * q_p, pmin)
            return p, _wood(rho, phi0, W, q_r, qc_r, qc_p), phi0, er0, False
    g1, g2, q_r, q_p = _residual(par, rho, e, W, W, e)
    qc_r, qc_p = _speeds(par, rho, e, W, W, e)
    p = W * q_r + (1.0 - W) * q_p
    if not math.isfinite(p):
        p = 0.0
    c = _wood(rho, W, W, q_r, qc_r, qc_p)
    if not math.isfinite(c):
        c = max(qc_r, qc_p) if math.isfinite(max(qc_r, qc_p)) else 1.0
    return max(p, pmin), c, W, e, False
