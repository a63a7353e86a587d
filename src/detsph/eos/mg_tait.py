"""Mie-Gruneisen EOS on a Tait cold curve: the paper's inert-material form (docs/method.md §5).

With delta = rho/rho0 the cold (reference) curve is the Tait isentrope through (rho0, e = 0)

    Pc(rho) = rho0 c0^2/n (delta^n - 1),
    Ec(rho) = c0^2/n [ (delta^(n-1) - 1)/(n-1) + 1/delta - 1 ]      (dEc/drho = Pc/rho^2),

and the thermal pressure acts on the energy above it with the constant Gruneisen
coefficient Gamma = h - 1 (the paper's "h"):

    P = Pc + (h - 1) rho (e - Ec).

Sound speed (exact, from c^2 = (dP/drho)_e + P/rho^2 (dP/de)_rho):

    c^2 = c0^2 delta^(n-1) + h (h - 1) (e - Ec),     floored at common.C2_MIN.

Temperature, with a constant specific heat Cv: e = Ec(rho) + Cv (T - Ts(rho)), where
Ts(rho) = T0 delta^(h-1) is the temperature on the reference isentrope e = Ec (d ln T = Gamma
d ln rho on an isentrope when Gamma is constant).  This is the thermodynamically consistent
form of T = T0 + (e - Ec)/Cv: both give T0 at the reference state, but only this one satisfies
the Maxwell relation (de/dV)_T = T (dP/dT)_V - P, which pressure-temperature equilibrium of a
mixture relies on.  e is measured from the reference state (rho0, e = 0, T0 = 298 K).

Parameter vector: ``rho0, c0, n, h, Cv``.
"""

from __future__ import annotations

import math

from ..jit import njit
from .common import C2_MIN, T0

NAME = "mg_tait"
#: deck parameters in the order of the parameter vector, with their dimension (None: a number)
PARAMS: dict[str, str | None] = {
    "rho0": "density",
    "c0": "velocity",
    "n": None,
    "h": None,
    "Cv": "specific_heat",
}
#: named indices into the parameter vector (the order of PARAMS)
RHO0, C0, N, H, CV = (list(PARAMS).index(k) for k in
    ("rho0", "c0", "n", "h", "Cv"))


def check(params: dict[str, float]) -> str | None:
    """Return a message when the parameters are unphysical, else None."""
    for key in ("rho0", "c0", "Cv"):
        if not params[key] > 0.0:
            return f"{key} must be > 0, got {params[key]}"
    if not params["n"] > 1.0:
        return f"n must be > 1, got {params['n']}"
    if not params["h"] >= 1.0:
        return f"h must be >= 1 (Gruneisen coefficient h - 1 >= 0), got {params['h']}"
    return None


@njit(inline="always")
def cold(rho: float, par):
    """Cold-curve pressure Pc and energy Ec at density rho."""
    rho0, c0, n = par[RHO0], par[C0], par[N]
    d = rho / rho0
    dn1 = d ** (n - 1.0)
    pc = rho0 * c0 * c0 / n * (dn1 * d - 1.0)
    ec = c0 * c0 / n * ((dn1 - 1.0) / (n - 1.0) + 1.0 / d - 1.0)
    return pc, ec


@njit(inline="always")
def pressure(rho: float, e: float, par) -> float:
    """P = Pc + (h - 1) rho (e - Ec)."""
    pc, ec = cold(rho, par)
    return pc + (par[H] - 1.0) * rho * (e - ec)


@njit(inline="always")
def sound_speed(rho: float, e: float, par) -> float:
    """c = sqrt(c0^2 delta^(n-1) + h (h-1) (e - Ec)), c^2 floored at C2_MIN."""
    c0, n, h = par[C0], par[N], par[H]
    pc, ec = cold(rho, par)
    c2 = c0 * c0 * (rho / par[RHO0]) ** (n - 1.0) + h * (h - 1.0) * (e - ec)
    return math.sqrt(c2) if c2 > C2_MIN else math.sqrt(C2_MIN)


@njit(inline="always")
def temperature(rho: float, e: float, par) -> float:
    """T = T0 delta^(h-1) + (e - Ec)/Cv (K)."""
    pc, ec = cold(rho, par)
    return T0 * (rho / par[RHO0]) ** (par[H] - 1.0) + (e - ec) / par[CV]


@njit(inline="always")
def energy_at_temperature(rho: float, T: float, par) -> float:
    """e = Ec + Cv (T - T0 delta^(h-1)), the inverse of ``temperature`` at fixed rho."""
    pc, ec = cold(rho, par)
    return ec + par[CV] * (T - T0 * (rho / par[RHO0]) ** (par[H] - 1.0))
