"""Jones-Wilkins-Lee EOS with a constant specific heat, for HE products and reactants.

With V = rho0/rho (relative volume) and E = e + e_ref the JWL's own specific energy:

    P = A (1 - w/(R1 V)) exp(-R1 V) + B (1 - w/(R2 V)) exp(-R2 V) + w rho E.

This is the usual energy form (E per unit mass; w rho E = w E_v/V with E_v = rho0 E per unit
initial volume).  Written with the temperature it is the form of Tarver's reactant and product
sets, P = A exp(-R1 V) + B exp(-R2 V) + w rho Cv T, with

    E = e0(V) + Cv T,   e0(V) = [ (A/R1) exp(-R1 V) + (B/R2) exp(-R2 V) ] / rho0,

e0 being the isentrope without the C V^-w term (the T = 0 isentrope of this form).  Every
JWL isentrope is E = e0(V) + k V^-w, and on it T = k V^-w/Cv (T ~ V^-w on an isentrope when
Gamma = w is constant), so T = (e + e_ref - e0(V))/Cv is exact and satisfies
(de/dV)_T = T (dP/dT)_V - P.

Energy convention (docs/method.md §5, "released by the burn source"):

* products: e is the specific internal energy including the heat Q released by the burn, on
  the scale where the unreacted HE at (rho0, T0) has e = 0; the published E0 (per unit initial
  volume) is rho0 Q, so the products at V = 1 with e = Q have E = E0/rho0.  Here e_ref = 0.
* reactant (unreacted JWL): e = 0 at the reference state (rho0, T0 = 298 K); e_ref is the
  JWL energy of that state, e_ref = e0(1) + Cv T0 [der] (``reference_offset``), which makes
  T(rho0, 0) = T0 and, for Tarver's LX-17 set, P(rho0, 0) = 0 to 2 MPa.  Equivalently
  T = T0 V^-w + (e - Es(V))/Cv with Es the isentrope through (V = 1, e = 0).

Sound speed (exact): c^2 = -f'(V) V/rho + w E + w P/rho, f the two exponential terms;
floored at common.C2_MIN (reactant sets with B < 0 reach c^2 <= 0 in strong tension).

Parameter vector: ``rho0, A, B, R1, R2, omega, Cv, e_ref``.
"""

from __future__ import annotations

import math

from ..jit import njit
from .common import C2_MIN, T0

NAME = "jwl"
#: deck parameters in the order of the parameter vector, with their dimension (None: a number)
PARAMS: dict[str, str | None] = {
    "rho0": "density",
    "A": "pressure",
    "B": "pressure",
    "R1": None,
    "R2": None,
    "omega": None,
    "Cv": "specific_heat",
    "e_ref": "specific_energy",
}
#: named indices into the parameter vector (the order of PARAMS)
RHO0, A, B, R1, R2, OMEGA, CV, E_REF = (list(PARAMS).index(k) for k in
    ("rho0", "A", "B", "R1", "R2", "omega", "Cv", "e_ref"))


def check(params: dict[str, float]) -> str | None:
    """Return a message when the parameters are unphysical, else None."""
    for key in ("rho0", "A", "R1", "R2", "omega", "Cv"):
        if not params[key] > 0.0:
            return f"{key} must be > 0, got {params[key]}"
    return None


def reference_offset(params: dict[str, float], t0: float = T0) -> float:
    """e_ref that puts the reference state (rho0, e = 0) at temperature t0 (a reactant's)."""
    a, b, r1, r2 = params["A"], params["B"], params["R1"], params["R2"]
    e0 = (a / r1 * math.exp(-r1) + b / r2 * math.exp(-r2)) / params["rho0"]
    return e0 + params["Cv"] * t0


@njit(inline="always")
def pressure(rho: float, e: float, par) -> float:
    """P = A (1 - w/(R1 V)) e^(-R1 V) + B (1 - w/(R2 V)) e^(-R2 V) + w rho (e + e_ref)."""
    a, b, r1, r2, w = par[A], par[B], par[R1], par[R2], par[OMEGA]
    v = par[RHO0] / rho
    return (a * (1.0 - w / (r1 * v)) * math.exp(-r1 * v)
            + b * (1.0 - w / (r2 * v)) * math.exp(-r2 * v)
            + w * rho * (e + par[E_REF]))


@njit(inline="always")
def sound_speed(rho: float, e: float, par) -> float:
    """c^2 = -f'(V) V/rho + w E + w P/rho, floored at C2_MIN."""
    a, b, r1, r2, w = par[A], par[B], par[R1], par[R2], par[OMEGA]
    v = par[RHO0] / rho
    x1 = math.exp(-r1 * v)
    x2 = math.exp(-r2 * v)
    big_e = e + par[E_REF]
    p = a * (1.0 - w / (r1 * v)) * x1 + b * (1.0 - w / (r2 * v)) * x2 + w * rho * big_e
    df = (a * x1 * (w / (r1 * v * v) - r1 + w / v)
          + b * x2 * (w / (r2 * v * v) - r2 + w / v))
    c2 = -df * v / rho + w * big_e + w * p / rho
    return math.sqrt(c2) if c2 > C2_MIN else math.sqrt(C2_MIN)


@njit(inline="always")
def cold_energy(rho: float, par) -> float:
    """e0(V) = [(A/R1) e^(-R1 V) + (B/R2) e^(-R2 V)]/rho0, the T = 0 isentrope (JWL scale)."""
    v = par[RHO0] / rho
    return (par[A] / par[R1] * math.exp(-par[R1] * v)
            + par[B] / par[R2] * math.exp(-par[R2] * v)) / par[RHO0]


@njit(inline="always")
def temperature(rho: float, e: float, par) -> float:
    """T = (e + e_ref - e0(V))/Cv (K)."""
    return (e + par[E_REF] - cold_energy(rho, par)) / par[CV]


@njit(inline="always")
def energy_at_temperature(rho: float, T: float, par) -> float:
    """e = e0(V) + Cv T - e_ref, the inverse of ``temperature`` at fixed rho."""
    return cold_energy(rho, par) + par[CV] * T - par[E_REF]
