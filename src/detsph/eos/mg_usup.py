"""Mie-Gruneisen EOS on the linear Us-up shock Hugoniot (docs/method.md §5), Gamma rho = const.

With eta = 1 - rho0/rho and G = Gamma0 rho0 (so Gamma(rho) = Gamma0 rho0/rho):

    P = Pr(eta) + G (e - Er(eta)).

Reference curve Pr, Er:

* compression, 0 <= eta <= eta_c: the shock Hugoniot of Us = c0 + s up from (rho0, P = 0, e = 0),
  Pr = rho0 c0^2 eta/(1 - s eta)^2 and Er = Pr eta/(2 rho0) (Rankine-Hugoniot energy);
* tension, eta < 0: the linear continuation Pr = rho0 c0^2 eta, Er = Pr eta/(2 rho0)
  = c0^2 eta^2/2 (our choice: Pr, Er and their first derivatives are continuous at eta = 0, so
  the sound speed is continuous there; Pr is monotone, unlike the Hugoniot form continued to
  eta < 0, which has a tension maximum at eta = -1/s);
* guard, eta > eta_c = (1 - DMIN)/s with DMIN = 0.1: the Hugoniot form diverges at eta = 1/s,
  so beyond 1 - s eta = 0.1 Pr continues linearly with the slope at eta_c (Er = Pr eta/(2 rho0)
  still); this is a compression of about 2.9 rho0 for PMMA, far beyond the states met here.

Sound speed (exact): c^2 = (Pr' - G Er') rho0/rho^2 + G P/rho^2, with ' = d/d eta; floored at
common.C2_MIN.

Temperature, with a constant Cv: e = Es(eta) + Cv (T - Ts(eta)), where Es is the isentrope
through the reference state (rho0, e = 0, T0 = 298 K) and Ts = T0 exp(Gamma0 eta) its
temperature (d ln T = Gamma d ln rho on an isentrope).  Solving de/d eta = P/rho0 along the
isentrope, with Er = Pr eta/(2 rho0) in every branch, gives

    Es(eta) = 1/(2 rho0) int_0^eta Pr(x) (2 - Gamma0 x) exp(Gamma0 (eta - x)) dx,

evaluated by 12-point Gauss-Legendre quadrature (split at eta_c).  This form is consistent
with the Maxwell relation (de/dV)_T = T (dP/dT)_V - P; using the Hugoniot energy as the
reference instead would give shocked states no entropy.

Parameter vector: ``rho0, c0, s, gamma0, Cv``.
"""

from __future__ import annotations

import math

from ..jit import njit
from .common import C2_MIN, GL_W, GL_X, T0

NAME = "mg_usup"
#: deck parameters in the order of the parameter vector, with their dimension (None: a number)
PARAMS: dict[str, str | None] = {
    "rho0": "density",
    "c0": "velocity",
    "s": None,
    "gamma0": None,
    "Cv": "specific_heat",
}
#: named indices into the parameter vector (the order of PARAMS)
RHO0, C0, S, GAMMA0, CV = (list(PARAMS).index(k) for k in
    ("rho0", "c0", "s", "gamma0", "Cv"))

#: the Hugoniot form is used while 1 - s eta >= DMIN; beyond it Pr continues linearly
DMIN = 0.1


def check(params: dict[str, float]) -> str | None:
    """Return a message when the parameters are unphysical, else None."""
    for key in ("rho0", "c0", "Cv"):
        if not params[key] > 0.0:
            return f"{key} must be > 0, got {params[key]}"
    if not params["s"] >= 0.0:
        return f"s must be >= 0, got {params['s']}"
    if not params["gamma0"] >= 0.0:
        return f"gamma0 must be >= 0, got {params['gamma0']}"
    return None


@njit(inline="always")
def _eta_c(s: float) -> float:
    return (1.0 - DMIN) / s if s > 0.0 else 2.0


@njit(inline="always")
def _hug(eta: float, k: float, s: float):
    """Hugoniot pressure and d/d eta, k = rho0 c0^2."""
    d = 1.0 - s * eta
    return k * eta / (d * d), k * (1.0 + s * eta) / (d * d * d)


@njit(inline="always")
def reference(eta: float, par):
    """Reference pressure Pr, energy Er and their derivatives d/d eta."""
    rho0, c0, s = par[RHO0], par[C0], par[S]
    k = rho0 * c0 * c0
    if eta < 0.0:
        pr, dpr = k * eta, k
    else:
        ec = _eta_c(s)
        if eta <= ec:
            pr, dpr = _hug(eta, k, s)
        else:
            pc, dpc = _hug(ec, k, s)
            pr, dpr = pc + dpc * (eta - ec), dpc
    er = pr * eta / (2.0 * rho0)
    der = (dpr * eta + pr) / (2.0 * rho0)
    return pr, dpr, er, der


@njit(inline="always")
def pressure(rho: float, e: float, par) -> float:
    """P = Pr + Gamma0 rho0 (e - Er)."""
    eta = 1.0 - par[RHO0] / rho
    pr, dpr, er, der = reference(eta, par)
    return pr + par[GAMMA0] * par[RHO0] * (e - er)


@njit(inline="always")
def sound_speed(rho: float, e: float, par) -> float:
    """c^2 = (Pr' - G Er') rho0/rho^2 + G P/rho^2, floored at C2_MIN."""
    rho0 = par[RHO0]
    g = par[GAMMA0] * rho0
    eta = 1.0 - rho0 / rho
    pr, dpr, er, der = reference(eta, par)
    p = pr + g * (e - er)
    c2 = ((dpr - g * der) * rho0 + g * p) / (rho * rho)
    return math.sqrt(c2) if c2 > C2_MIN else math.sqrt(C2_MIN)


@njit(inline="always")
def _isentrope_part(a: float, b: float, eta: float, par) -> float:
    """int_a^b Pr(x) (2 - Gamma0 x) exp(Gamma0 (eta - x)) dx by Gauss-Legendre."""
    g0 = par[GAMMA0]
    acc = 0.0
    for i in range(GL_X.size):
        x = a + (b - a) * GL_X[i]
        pr = reference(x, par)[0]
        acc += GL_W[i] * pr * (2.0 - g0 * x) * math.exp(g0 * (eta - x))
    return acc * (b - a)


@njit(inline="always")
def isentrope(rho: float, par):
    """Energy Es and temperature Ts on the isentrope through (rho0, e = 0, T0)."""
    rho0 = par[RHO0]
    eta = 1.0 - rho0 / rho
    ec = _eta_c(par[S])
    if eta > ec:
        q = _isentrope_part(0.0, ec, eta, par) + _isentrope_part(ec, eta, eta, par)
    else:
        q = _isentrope_part(0.0, eta, eta, par)
    return q / (2.0 * rho0), T0 * math.exp(par[GAMMA0] * eta)


@njit(inline="always")
def temperature(rho: float, e: float, par) -> float:
    """T = Ts + (e - Es)/Cv (K)."""
    es, ts = isentrope(rho, par)
    return ts + (e - es) / par[CV]


@njit(inline="always")
def energy_at_temperature(rho: float, T: float, par) -> float:
    """e = Es + Cv (T - Ts), the inverse of ``temperature`` at fixed rho."""
    es, ts = isentrope(rho, par)
    return es + par[CV] * (T - ts)
