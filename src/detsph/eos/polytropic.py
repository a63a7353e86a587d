"""Polytropic (ideal-gas) EOS, P = (gamma - 1) rho E (docs/method.md §5).

Used for the detonation products of problem 1 (gamma = 2.963158 from the paper's CJ state,
docs/method.md §7) and for the gas-dynamics verification tests (Sod, gamma = 1.4).
Parameter vector: ``par[GAMMA] = gamma``.
"""

from __future__ import annotations

import math

from ..jit import njit

NAME = "polytropic"
#: deck parameters in the order of the parameter vector, with their dimension (None: a number)
PARAMS: dict[str, str | None] = {"gamma": None}
#: named index into the parameter vector (the order of PARAMS)
GAMMA = list(PARAMS).index("gamma")


def check(params: dict[str, float]) -> str | None:
    """Return a message when the parameters are unphysical, else None."""
    if not params["gamma"] > 1.0:
        return f"gamma must be > 1, got {params['gamma']}"
    return None


@njit(inline="always")
def pressure(rho: float, e: float, par) -> float:
    """P = (gamma - 1) rho e."""
    return (par[GAMMA] - 1.0) * rho * e


@njit(inline="always")
def sound_speed(rho: float, e: float, par) -> float:
    """c = sqrt(gamma (gamma - 1) e); zero for e <= 0 (cold unreacted HE carries no pressure)."""
    g = par[GAMMA]
    c2 = g * (g - 1.0) * e
    return math.sqrt(c2) if c2 > 0.0 else 0.0
