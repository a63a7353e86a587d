"""Exact Sedov-Taylor point-blast solution in a uniform ideal gas.

References: L. I. Sedov, *Similarity and Dimensional Methods in Mechanics* (1959), ch. IV;
J. R. Kamm and F. X. Timmes, "On efficient generation of numerically robust Sedov solutions",
LA-UR-07-2849 (2007), whose closed-form parametrisation of the self-similar profiles is used
here (their "standard" case with uniform ambient density, w = 0); the solution is also
documented in LANL's ExactPack.

The energy E0 is released at t = 0 at the origin of a cold (p = 0) gas of density rho0 in
planar (j = 1, E0 per unit area), cylindrical (j = 2, E0 per unit length: detsph's 2D runs) or
spherical (j = 3) geometry.  The shock is at

    r_2 = xi0 (E0 t^2 / rho0)^(1 / (j + 2)),   U = dr_2/dt = 2 r_2 / ((j + 2) t),

with the strong-shock states rho_2 = rho0 (gamma + 1)/(gamma - 1), u_2 = 2 U/(gamma + 1),
p_2 = 2 rho0 U^2/(gamma + 1), and behind it rho = rho_2 g(lambda), u = u_2 f(lambda),
p = p_2 h(lambda) with lambda = r / r_2.  Kamm and Timmes write lambda, f, g, h as products of
powers of four linear functions x1..x4 of the similarity velocity V = u t / r, which runs from
V0 = 2/((j + 2) gamma) at the centre to V2 = 4/((j + 2)(gamma + 1)) at the shock.  Here V is
parametrised by s in [0, 1] through x2 = s^q, q = -1/alpha2, so that lambda is close to linear
in s (lambda ~ x2^(-alpha2) near the centre, a very steep function of V).

The constant xi0 = alpha^(-1/(j + 2)) follows from the energy integral

    E0 = alpha rho0 r_2^(j + 2) / t^2,
    alpha = 8 sigma_j / ((j + 2)^2 (gamma^2 - 1)) * int_0^1 (g f^2 + h) lambda^(j - 1) dlambda,

with sigma_j = 2, 2 pi, 4 pi (in planar geometry E0 is the energy of both half-spaces); it is
computed here by Gauss-Legendre quadrature in s.  For gamma = 1.4 it gives alpha = 0.98407
(j = 2, xi0 = 1.00402) and 0.85107 (j = 3), the values Kamm and Timmes tabulate, and 1.07749
for j = 1 (0.53874 per half-space).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

#: the geometry factor sigma_j of the volume element sigma_j r^(j - 1) dr
SIGMA = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}


@lru_cache(maxsize=32)
def _constants(gamma: float, j: int) -> dict[str, float]:
    """Kamm and Timmes' exponents and coefficients for w = 0 (uniform ambient density)."""
    if j not in (1, 2, 3):
        raise ValueError(f"geometry j must be 1, 2 or 3, got {j}")
    if not gamma > 1.0:
        raise ValueError(f"gamma must be > 1, got {gamma}")
    g = gamma
    den_d = (j + 2) * (g + 1) - 2 * (2 + j * (g - 1))
    if abs(2.0 - g) < 1e-6 or abs(den_d) < 1e-6:
        raise ValueError(f"gamma = {g}, j = {j} is one of Kamm and Timmes' singular cases "
                         "(gamma = 2, or gamma = 7 in spherical geometry): not supported")
    c = dict(
        a=(j + 2) * (g + 1) / 4.0,
        b=(g + 1) / (g - 1),
        c=(j + 2) * g / 2.0,
        d=(j + 2) * (g + 1) / den_d,
        e=(2 + j * (g - 1)) / 2.0,
        a0=2.0 / (j + 2),
        a2=-(g - 1) / (2 * (g - 1) + j),
        a3=j / (2 * (g - 1) + j),
        a5=-2.0 / (2 - g),
    )
    c["a1"] = (j + 2) * g / (2 + j * (g - 1)) * (2 * j * (2 - g) / (g * (j + 2) ** 2) - c["a2"])
    c["a4"] = c["a1"] * (j + 2) / (2 - g)
    c["q"] = -1.0 / c["a2"]
    return c


def _profiles(s: np.ndarray, gamma: float, j: int) -> dict[str, np.ndarray]:
    """lambda = r/r_2, f = u/u_2, g = rho/rho_2, h = p/p_2 and dlambda/ds at parameters s in
    [0, 1] (s = 0: the centre, s = 1: the shock)."""
    k = _constants(gamma, j)
    s = np.asarray(s, float)
    x2 = s ** k["q"]
    v = (1.0 + x2 / k["b"]) / k["c"]
    x1 = k["a"] * v
    x3 = k["d"] * (1.0 - k["e"] * v)
    x4 = k["b"] * (1.0 - k["c"] * v / gamma)
    lam = x1 ** (-k["a0"]) * s * x3 ** (-k["a1"])
    f = x1 * lam
    g = s ** (k["q"] * k["a3"]) * x3 ** k["a4"] * x4 ** k["a5"]
    h = x1 ** (k["a0"] * j) * x3 ** (k["a4"] - 2.0 * k["a1"]) * x4 ** (1.0 + k["a5"])
    dv_ds = k["q"] * s ** (k["q"] - 1.0) / (k["b"] * k["c"])
    dlnlam_dv = -k["a0"] * k["a"] / x1 + k["a1"] * k["d"] * k["e"] / x3
    dlam_ds = x1 ** (-k["a0"]) * x3 ** (-k["a1"]) + lam * dlnlam_dv * dv_ds
    return {"lam": lam, "f": f, "g": g, "h": h, "dlam_ds": dlam_ds}


@lru_cache(maxsize=32)
def sedov_alpha(gamma: float = 1.4, j: int = 2, nodes: int = 64) -> float:
    """The energy-integral constant alpha (E0 = alpha rho0 r_2^(j+2) / t^2), by Gauss-Legendre
    quadrature in s; about 0.9840 for gamma = 1.4, j = 2 (Kamm and Timmes 2007)."""
    xg, wg = np.polynomial.legendre.leggauss(nodes)
    s = 0.5 * (xg + 1.0)
    pr = _profiles(s, gamma, j)
    integrand = (pr["g"] * pr["f"] ** 2 + pr["h"]) * pr["lam"] ** (j - 1) * pr["dlam_ds"]
    integral = 0.5 * float(np.sum(wg * integrand))
    return 8.0 * SIGMA[j] * integral / ((j + 2) ** 2 * (gamma * gamma - 1.0))


def sedov_xi0(gamma: float = 1.4, j: int = 2) -> float:
    """xi0 = alpha^(-1/(j + 2)): r_2 = xi0 (E0 t^2/rho0)^(1/(j+2)) (about 1.004 for j = 2,
    gamma = 1.4)."""
    return sedov_alpha(gamma, j) ** (-1.0 / (j + 2))


def sedov_shock_radius(t: float | np.ndarray, E0: float, rho0: float = 1.0,
                       gamma: float = 1.4, j: int = 2) -> float | np.ndarray:
    """Shock radius r_2 = xi0 (E0 t^2 / rho0)^(1/(j + 2))."""
    t = np.asarray(t, float)
    return sedov_xi0(gamma, j) * (E0 * t * t / rho0) ** (1.0 / (j + 2))


def _invert(lam: np.ndarray, gamma: float, j: int, iterations: int = 60) -> np.ndarray:
    """Parameters s in [0, 1] with lambda(s) = lam (lambda increases with s), by bisection."""
    lo = np.zeros_like(lam)
    hi = np.ones_like(lam)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        below = _profiles(mid, gamma, j)["lam"] < lam
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    return 0.5 * (lo + hi)


def sedov_exact(r: np.ndarray, t: float, E0: float, rho0: float = 1.0, gamma: float = 1.4,
                j: int = 2) -> dict[str, np.ndarray]:
    """Exact Sedov state at radii r (>= 0) and time t > 0 for the blast energy E0.

    Returns ``dict(rho, u, p)`` (density, radial velocity, pressure), arrays shaped like r; the
    undisturbed gas ahead of the shock has rho0, u = 0, p = 0, and a point on the shock gets
    the post-shock state.  In 2D (j = 2) E0 is the energy per unit length of the full plane:
    a quarter-plane run with two symmetry planes carries E0/4.
    """
    if not t > 0.0:
        raise ValueError(f"t must be > 0, got {t}")
    if not (E0 > 0.0 and rho0 > 0.0):
        raise ValueError("E0 and rho0 must be positive")
    r = np.abs(np.asarray(r, float))
    r2 = float(sedov_shock_radius(t, E0, rho0, gamma, j))
    us = 2.0 * r2 / ((j + 2) * t)
    lam = r / r2
    inside = lam <= 1.0
    rho = np.full(r.shape, float(rho0))
    u = np.zeros(r.shape)
    p = np.zeros(r.shape)
    if np.any(inside):
        pr = _profiles(_invert(lam[inside], gamma, j), gamma, j)
        rho[inside] = rho0 * (gamma + 1.0) / (gamma - 1.0) * pr["g"]
        u[inside] = 2.0 * us / (gamma + 1.0) * pr["f"]
        p[inside] = 2.0 * rho0 * us * us / (gamma + 1.0) * pr["h"]
    return {"rho": rho, "u": u, "p": p}
