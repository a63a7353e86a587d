"""Exact solution of Noh's implosion problem (W. F. Noh, J. Comput. Phys. 72 (1987) 78-120,
section 3; also documented in LANL's ExactPack).

A cold (p = 0) ideal gas of density rho0 moves towards the origin with the uniform speed u0
in planar (j = 1), cylindrical (j = 2) or spherical (j = 3) geometry.  An infinitely strong
shock leaves the origin at the constant speed

    D = u0 (gamma - 1) / 2,        r_s = D t,

and brings the gas to rest.  Behind it (r < r_s) the state is uniform,

    rho = rho0 ((gamma + 1) / (gamma - 1))^j,   u = 0,   e = u0^2 / 2,   p = (gamma - 1) rho e;

ahead of it (r > r_s) the gas still falls in freely, u = -u0, p = e = 0, and converges:

    rho = rho0 (1 + u0 t / r)^(j - 1).

For the 2D cylindrical problem with gamma = 5/3, rho0 = u0 = 1 (docs/method.md §8): r_s = t / 3,
post-shock rho = 16, e = 1/2, p = 16/3.  The numbers are dimensionless; detsph reads them in its
internal units (mm, us, g/cm^3, km/s, GPa, kJ/g), which are mutually consistent.
"""

from __future__ import annotations

import numpy as np


def noh_shock_radius(t: float | np.ndarray, gamma: float = 5.0 / 3.0,
                     u0: float = 1.0) -> float | np.ndarray:
    """Shock radius r_s = u0 t (gamma - 1) / 2 (independent of the geometry)."""
    return u0 * np.asarray(t, float) * (gamma - 1.0) / 2.0


def noh_post_shock_density(gamma: float = 5.0 / 3.0, rho0: float = 1.0, j: int = 2) -> float:
    """Uniform density behind the shock, rho0 ((gamma + 1) / (gamma - 1))^j (16 for j = 2,
    gamma = 5/3)."""
    return rho0 * ((gamma + 1.0) / (gamma - 1.0)) ** j


def noh_exact(r: np.ndarray, t: float, gamma: float = 5.0 / 3.0, rho0: float = 1.0,
              u0: float = 1.0, j: int = 2) -> dict[str, np.ndarray]:
    """Exact Noh state at radii r (>= 0) and time t (>= 0).

    Returns ``dict(rho, u, p, e)``: density, radial velocity (negative: inwards), pressure and
    specific internal energy, arrays shaped like r.  ``j`` is the geometry (1 planar,
    2 cylindrical, the default for detsph's 2D runs, 3 spherical).  A point exactly on the shock
    gets the post-shock state.
    """
    if j not in (1, 2, 3):
        raise ValueError(f"geometry j must be 1, 2 or 3, got {j}")
    if not gamma > 1.0:
        raise ValueError(f"gamma must be > 1, got {gamma}")
    r = np.abs(np.asarray(r, float))
    t = float(t)
    if t < 0.0:
        raise ValueError(f"t must be >= 0, got {t}")
    rs = float(noh_shock_radius(t, gamma, u0))
    shocked = r <= rs if t > 0.0 else np.zeros(r.shape, bool)
    converge = np.where(r > 0.0, 1.0 + u0 * t / np.where(r > 0.0, r, 1.0), 1.0)
    rho_pre = rho0 * converge ** (j - 1)
    rho_post = noh_post_shock_density(gamma, rho0, j)
    e_post = 0.5 * u0 * u0
    rho = np.where(shocked, rho_post, rho_pre)
    u = np.where(shocked, 0.0, -u0)
    e = np.where(shocked, e_post, 0.0)
    p = (gamma - 1.0) * rho * e
    return {"rho": rho, "u": u, "p": p, "e": e}
