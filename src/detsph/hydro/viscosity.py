"""Monaghan artificial viscosity (paper eq. after (4); Monaghan & Gingold 1983, Monaghan 1992).

    q_ik = 2/(rho_i + rho_k) * ( -alpha mu_ik (c_i + c_k)/2 + beta mu_ik^2 ),
    mu_ik = h (U_i - U_k).(r_i - r_k) / (|r_i - r_k|^2 + eta^2)   when approaching, else 0,

with eta^2 = 0.01 h^2 (``eta2`` is the factor in front of h^2).  q_ik enters the momentum and
energy equations next to P_i/rho_i^2 + P_k/rho_k^2.
"""

from __future__ import annotations

from ..jit import njit


@njit(inline="always")
def monaghan(vdotr: float, r2: float, h: float, rho_i: float, rho_k: float, c_i: float,
             c_k: float, alpha: float, beta: float, eta2: float):
    """Return (q_ik, mu_ik) for one pair; mu_ik <= 0, and both vanish for receding pairs."""
    if vdotr >= 0.0:
        return 0.0, 0.0
    mu = h * vdotr / (r2 + eta2 * h * h)
    q = 2.0 / (rho_i + rho_k) * (-alpha * mu * 0.5 * (c_i + c_k) + beta * mu * mu)
    return q, mu
