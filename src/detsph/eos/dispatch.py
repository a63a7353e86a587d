"""Pure-phase EOS dispatch by kind (see ``detsph.eos`` for the interface).

Equations of state behind one interface.

Every EOS module provides ``NAME``, ``PARAMS`` (deck parameter names and dimensions, in the
order of the parameter vector), ``check(params)`` and pure @njit scalar functions
``pressure(rho, e, par)`` and ``sound_speed(rho, e, par)``; the modules with a temperature
(all but polytropic) also provide ``temperature(rho, e, par)`` (K) and its inverse in e at
fixed rho, ``energy_at_temperature(rho, T, par)``.  The solver stores one EOS kind and one
parameter vector per material; ``state`` dispatches on the kind and applies the material's
tension floor, ``temperature_of`` and ``energy_of`` dispatch the temperature functions, and
``pressure_temperature`` gives both for the mixture solve, and ``update_state`` is the
parallel driver over particles.

Modules: polytropic (gamma), mg_tait (the paper's Mie-Gruneisen on a Tait cold curve),
mg_usup (Mie-Gruneisen on a linear Us-up Hugoniot), jwl (JWL with constant Cv).
"""

from __future__ import annotations

import numpy as np

from ..jit import njit
from . import jwl, mg_tait, mg_usup, polytropic

#: EOS modules by kind id (the index is stored per material)
MODULES = (polytropic, mg_tait, mg_usup, jwl)
KINDS = {m.NAME: k for k, m in enumerate(MODULES)}
#: length of the per-material parameter vector
NPAR = 16  # one phase; a mixture packs two of these (eos.NPAR_MAT)

POLYTROPIC = KINDS["polytropic"]
MG_TAIT = KINDS["mg_tait"]
MG_USUP = KINDS["mg_usup"]
JWL = KINDS["jwl"]

assert all(len(m.PARAMS) <= NPAR for m in MODULES)


@njit(inline="always")
def state(kind: int, par, pmin: float, rho: float, e: float):
    """Pressure and sound speed of one particle; pressure floored at the tension limit pmin.
    Inlined into the per-particle loops (a call per particle cost as much as a JWL state)."""
    if kind == POLYTROPIC:
        p = polytropic.pressure(rho, e, par)
        c = polytropic.sound_speed(rho, e, par)
    elif kind == MG_TAIT:
        p = mg_tait.pressure(rho, e, par)
        c = mg_tait.sound_speed(rho, e, par)
    elif kind == MG_USUP:
        p = mg_usup.pressure(rho, e, par)
        c = mg_usup.sound_speed(rho, e, par)
    elif kind == JWL:
        p = jwl.pressure(rho, e, par)
        c = jwl.sound_speed(rho, e, par)
    else:
        p = np.nan
        c = np.nan
    if p < pmin:
        p = pmin
    return p, c


@njit(inline="always")
def pressure_temperature(kind: int, par, rho: float, e: float):
    """(P without the tension floor, T) of one phase, in one inlined body so that the terms
    the two share (JWL's exponentials, the cold curves) are computed once: the mixture
    solve's residual needs no sound speed.  The same expressions as ``state`` and
    ``temperature_of``, so the same bits."""
    if kind == POLYTROPIC:
        return polytropic.pressure(rho, e, par), np.nan
    elif kind == MG_TAIT:
        return mg_tait.pressure(rho, e, par), mg_tait.temperature(rho, e, par)
    elif kind == MG_USUP:
        return mg_usup.pressure(rho, e, par), mg_usup.temperature(rho, e, par)
    elif kind == JWL:
        return jwl.pressure(rho, e, par), jwl.temperature(rho, e, par)
    return np.nan, np.nan


@njit
def temperature_of(kind: int, par, rho: float, e: float) -> float:
    """Temperature (K) of one particle; NaN for an EOS without one (polytropic)."""
    if kind == MG_TAIT:
        return mg_tait.temperature(rho, e, par)
    elif kind == MG_USUP:
        return mg_usup.temperature(rho, e, par)
    elif kind == JWL:
        return jwl.temperature(rho, e, par)
    return np.nan


@njit
def energy_of(kind: int, par, rho: float, T: float) -> float:
    """Specific internal energy (kJ/g) at density rho and temperature T; NaN without one."""
    if kind == MG_TAIT:
        return mg_tait.energy_at_temperature(rho, T, par)
    elif kind == MG_USUP:
        return mg_usup.energy_at_temperature(rho, T, par)
    elif kind == JWL:
        return jwl.energy_at_temperature(rho, T, par)
    return np.nan


