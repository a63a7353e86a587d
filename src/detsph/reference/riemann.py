"""Exact solution of the Riemann problem for ideal (polytropic) gases.

The solver follows the classical approach of

    E. F. Toro, *Riemann Solvers and Numerical Methods for Fluid Dynamics*,
    3rd ed., Springer (2009), chapter 4:

* section 4.2: the star-region pressure ``p*`` is the root of
  ``f(p) = f_L(p) + f_R(p) + (u_R - u_L)``, where ``f_K`` is the shock
  (Rankine-Hugoniot) branch for ``p > p_K`` and the rarefaction (isentropic)
  branch for ``p <= p_K``; ``u* = (u_L + u_R)/2 + (f_R(p*) - f_L(p*))/2``;
* section 4.3: Newton-Raphson iteration on ``f`` started from the adaptive
  PVRS / two-rarefaction / two-shock guess;
* section 4.5: sampling of the self-similar solution at ``S = (x - x0)/t``;
* section 4.6: the pressure-positivity (vacuum-generation) condition
  ``2 c_L/(gamma_L - 1) + 2 c_R/(gamma_R - 1) <= u_R - u_L``.

The left and right gases may have different ratios of specific heats. The
code is unit-agnostic: any coherent unit system works (in detsph: mm, us,
g/cm^3, km/s, GPa, kJ/g).

The Sod shock tube is G. A. Sod, J. Comput. Phys. 27 (1978) 1-31.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["riemann_sample", "riemann_star", "riemann_wave_speeds", "sod_exact"]

_TOL = 1.0e-12
_MAX_ITER = 100

SOD_LEFT = (1.0, 0.0, 1.0)
SOD_RIGHT = (0.125, 0.0, 0.1)


def _check_state(rho: float, p: float, gamma: float, side: str) -> float:
    """Validate a primitive state and return its sound speed ``sqrt(gamma p/rho)``."""
    if not (gamma > 1.0):
        raise ValueError(f"gamma_{side} must be > 1, got {gamma}")
    if not (rho > 0.0):
        raise ValueError(f"rho_{side} must be > 0, got {rho}")
    if not (p > 0.0):
        raise ValueError(f"p_{side} must be > 0, got {p}")
    return float(np.sqrt(gamma * p / rho))


def _pressure_function(p: float, rho: float, pk: float, ck: float, g: float) -> tuple[float, float]:
    """Return ``f_K(p)`` and ``f_K'(p)`` (Toro 2009, section 4.2 and 4.3.1).

    Shock branch (``p > p_K``)::

        f_K = (p - p_K) sqrt(A_K / (p + B_K)),  A_K = 2/((g+1) rho_K),
        B_K = (g-1)/(g+1) p_K

    Rarefaction branch (``p <= p_K``)::

        f_K = 2 c_K/(g-1) ((p/p_K)^((g-1)/(2g)) - 1)
    """
    if p > pk:
        a = 2.0 / ((g + 1.0) * rho)
        b = (g - 1.0) / (g + 1.0) * pk
        q = np.sqrt(a / (p + b))
        f = (p - pk) * q
        df = q * (1.0 - 0.5 * (p - pk) / (b + p))
    else:
        pr = p / pk
        f = 2.0 * ck / (g - 1.0) * (pr ** ((g - 1.0) / (2.0 * g)) - 1.0)
        df = 1.0 / (rho * ck) * pr ** (-(g + 1.0) / (2.0 * g))
    return float(f), float(df)


def _initial_guess(
    rho_l: float,
    u_l: float,
    p_l: float,
    c_l: float,
    rho_r: float,
    u_r: float,
    p_r: float,
    c_r: float,
    g_l: float,
    g_r: float,
) -> float:
    """Adaptive initial guess for ``p*`` (Toro 2009, section 4.3).

    Uses the primitive-variable (PVRS) estimate when it lies between ``p_L`` and
    ``p_R`` and the jump is mild, the two-rarefaction (TRRS) estimate when both
    waves are rarefactions and the two-shock (TSRS) estimate otherwise.
    """
    p_min, p_max = min(p_l, p_r), max(p_l, p_r)
    p_pv = 0.5 * (p_l + p_r) - 0.125 * (u_r - u_l) * (rho_l + rho_r) * (c_l + c_r)
    p_pv = max(p_pv, _TOL * p_min)
    if p_max / p_min < 2.0 and p_min <= p_pv <= p_max:
        return p_pv
    if p_pv < p_min:
        # two-rarefaction approximation: exact for two rarefactions when
        # gamma_L == gamma_R; with different gammas the mean gamma is used and
        # Newton iteration removes the error
        g = 0.5 * (g_l + g_r)
        z = (g - 1.0) / (2.0 * g)
        num = c_l + c_r - 0.5 * (g - 1.0) * (u_r - u_l)
        den = c_l / p_l**z + c_r / p_r**z
        if num <= 0.0:
            return _TOL * p_min
        return max((num / den) ** (1.0 / z), _TOL * p_min)
    # two-shock approximation
    a_l = 2.0 / ((g_l + 1.0) * rho_l)
    b_l = (g_l - 1.0) / (g_l + 1.0) * p_l
    a_r = 2.0 / ((g_r + 1.0) * rho_r)
    b_r = (g_r - 1.0) / (g_r + 1.0) * p_r
    g_l_ = np.sqrt(a_l / (p_pv + b_l))
    g_r_ = np.sqrt(a_r / (p_pv + b_r))
    p_ts = (g_l_ * p_l + g_r_ * p_r - (u_r - u_l)) / (g_l_ + g_r_)
    return max(float(p_ts), _TOL * p_min)


def riemann_star(
    rho_l: float,
    u_l: float,
    p_l: float,
    rho_r: float,
    u_r: float,
    p_r: float,
    gamma: float = 1.4,
    gamma_r: float | None = None,
) -> tuple[float, float]:
    """Exact star-region pressure and velocity of the ideal-gas Riemann problem.

    Newton-Raphson solution of ``f(p) = f_L(p) + f_R(p) + u_R - u_L = 0``
    (Toro 2009, sections 4.2-4.3), converged to a relative pressure change
    below 1e-12.

    Parameters
    ----------
    rho_l, u_l, p_l, rho_r, u_r, p_r:
        Left and right primitive states (density, velocity, pressure).
    gamma:
        Ratio of specific heats of the left gas (and of the right gas when
        ``gamma_r`` is None).
    gamma_r:
        Optional ratio of specific heats of the right gas.

    Returns
    -------
    (p_star, u_star)

    Raises
    ------
    ValueError
        For non-physical input states, or if the data generate vacuum
        (pressure-positivity condition, Toro 2009, section 4.6).
    """
    g_l = float(gamma)
    g_r = g_l if gamma_r is None else float(gamma_r)
    c_l = _check_state(rho_l, p_l, g_l, "l")
    c_r = _check_state(rho_r, p_r, g_r, "r")
    du = u_r - u_l
    if 2.0 * c_l / (g_l - 1.0) + 2.0 * c_r / (g_r - 1.0) <= du:
        raise ValueError("initial data generate vacuum (pressure positivity condition violated)")

    p = _initial_guess(rho_l, u_l, p_l, c_l, rho_r, u_r, p_r, c_r, g_l, g_r)
    p_floor = _TOL * min(p_l, p_r)
    for _ in range(_MAX_ITER):
        f_l, df_l = _pressure_function(p, rho_l, p_l, c_l, g_l)
        f_r, df_r = _pressure_function(p, rho_r, p_r, c_r, g_r)
        p_new = p - (f_l + f_r + du) / (df_l + df_r)
        if p_new <= 0.0:
            p_new = max(0.5 * p, p_floor)
        change = 2.0 * abs(p_new - p) / (p_new + p)
        p = p_new
        if change < _TOL:
            break
    else:  # pragma: no cover - Newton on f(p) is monotone and convex; never expected
        raise RuntimeError("Newton iteration for p* did not converge")
    f_l, _ = _pressure_function(p, rho_l, p_l, c_l, g_l)
    f_r, _ = _pressure_function(p, rho_r, p_r, c_r, g_r)
    u = 0.5 * (u_l + u_r) + 0.5 * (f_r - f_l)
    return float(p), float(u)


def riemann_wave_speeds(
    left: Sequence[float],
    right: Sequence[float],
    gamma: float = 1.4,
    gamma_r: float | None = None,
) -> dict[str, float | str]:
    """Wave pattern of the exact Riemann solution (Toro 2009, section 4.4).

    Returns a dict with ``p_star``, ``u_star``, ``rho_star_l``, ``rho_star_r``,
    ``left_wave`` / ``right_wave`` (``"shock"`` or ``"rarefaction"``) and the
    speeds ``s_l_head``, ``s_l_tail``, ``s_r_tail``, ``s_r_head`` (for a shock
    head and tail coincide and equal the shock speed). The contact moves with
    ``u_star``.
    """
    rho_l, u_l, p_l = (float(v) for v in left)
    rho_r, u_r, p_r = (float(v) for v in right)
    g_l = float(gamma)
    g_r = g_l if gamma_r is None else float(gamma_r)
    p_s, u_s = riemann_star(rho_l, u_l, p_l, rho_r, u_r, p_r, g_l, g_r)
    c_l = np.sqrt(g_l * p_l / rho_l)
    c_r = np.sqrt(g_r * p_r / rho_r)
    out: dict[str, float | str] = {"p_star": p_s, "u_star": u_s}

    # left wave
    prat = p_s / p_l
    gm = (g_l - 1.0) / (g_l + 1.0)
    if p_s > p_l:
        s = u_l - c_l * np.sqrt((g_l + 1.0) / (2.0 * g_l) * prat + (g_l - 1.0) / (2.0 * g_l))
        out.update(
            left_wave="shock",
            s_l_head=float(s),
            s_l_tail=float(s),
            rho_star_l=float(rho_l * (prat + gm) / (gm * prat + 1.0)),
        )
    else:
        c_s = c_l * prat ** ((g_l - 1.0) / (2.0 * g_l))
        out.update(
            left_wave="rarefaction",
            s_l_head=float(u_l - c_l),
            s_l_tail=float(u_s - c_s),
            rho_star_l=float(rho_l * prat ** (1.0 / g_l)),
        )

    # right wave
    prat = p_s / p_r
    gm = (g_r - 1.0) / (g_r + 1.0)
    if p_s > p_r:
        s = u_r + c_r * np.sqrt((g_r + 1.0) / (2.0 * g_r) * prat + (g_r - 1.0) / (2.0 * g_r))
        out.update(
            right_wave="shock",
            s_r_head=float(s),
            s_r_tail=float(s),
            rho_star_r=float(rho_r * (prat + gm) / (gm * prat + 1.0)),
        )
    else:
        c_s = c_r * prat ** ((g_r - 1.0) / (2.0 * g_r))
        out.update(
            right_wave="rarefaction",
            s_r_head=float(u_r + c_r),
            s_r_tail=float(u_s + c_s),
            rho_star_r=float(rho_r * prat ** (1.0 / g_r)),
        )
    return out


def riemann_sample(
    x: np.ndarray | float,
    t: float,
    x0: float = 0.0,
    left: Sequence[float] = SOD_LEFT,
    right: Sequence[float] = SOD_RIGHT,
    gamma: float = 1.4,
    gamma_r: float | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Sample the exact Riemann solution at positions ``x`` and time ``t``.

    The self-similar solution is evaluated at ``S = (x - x0)/t`` following
    Toro (2009), section 4.5 (left and right shocks via the Rankine-Hugoniot
    star densities, rarefaction fans via the isentropic fan relations), fully
    vectorised over ``x``. For ``t <= 0`` the initial discontinuity is returned
    (left state for ``x < x0``, right state for ``x >= x0``).

    Parameters
    ----------
    x:
        Sample positions (any shape).
    t:
        Time.
    x0:
        Initial position of the discontinuity.
    left, right:
        Primitive states ``(rho, u, p)``.
    gamma, gamma_r:
        Ratios of specific heats of the left and (optionally) right gas.

    Returns
    -------
    (rho, u, p, e)
        Arrays of the shape of ``x``; ``e = p/((gamma_K - 1) rho)`` is the
        specific internal energy, with ``gamma_K`` of the gas at that point
        (left gas for ``S < u*``).
    """
    x = np.asarray(x, dtype=float)
    rho_l, u_l, p_l = (float(v) for v in left)
    rho_r, u_r, p_r = (float(v) for v in right)
    g_l = float(gamma)
    g_r = g_l if gamma_r is None else float(gamma_r)

    if t <= 0.0:
        is_l = x < x0
        rho = np.where(is_l, rho_l, rho_r)
        u = np.where(is_l, u_l, u_r)
        p = np.where(is_l, p_l, p_r)
        e = np.asarray(p / (np.where(is_l, g_l, g_r) - 1.0) / rho)
        return rho, u, p, e

    w = riemann_wave_speeds(left, right, g_l, g_r)
    p_s, u_s = float(w["p_star"]), float(w["u_star"])
    c_l = np.sqrt(g_l * p_l / rho_l)
    c_r = np.sqrt(g_r * p_r / rho_r)
    s = (x - x0) / t

    rho = np.empty_like(s)
    u = np.empty_like(s)
    p = np.empty_like(s)

    # ---- left of the contact (S < u*) ----
    lhs = s < u_s
    head, tail = float(w["s_l_head"]), float(w["s_l_tail"])
    m_l = lhs & (s < head)
    m_star = lhs & (s >= tail)
    m_fan = lhs & ~m_l & ~m_star
    rho[m_l], u[m_l], p[m_l] = rho_l, u_l, p_l
    rho[m_star], u[m_star], p[m_star] = float(w["rho_star_l"]), u_s, p_s
    if np.any(m_fan):
        sf = s[m_fan]
        base = 2.0 / (g_l + 1.0) + (g_l - 1.0) / ((g_l + 1.0) * c_l) * (u_l - sf)
        rho[m_fan] = rho_l * base ** (2.0 / (g_l - 1.0))
        u[m_fan] = 2.0 / (g_l + 1.0) * (c_l + 0.5 * (g_l - 1.0) * u_l + sf)
        p[m_fan] = p_l * base ** (2.0 * g_l / (g_l - 1.0))

    # ---- right of the contact (S >= u*) ----
    rhs = ~lhs
    head, tail = float(w["s_r_head"]), float(w["s_r_tail"])
    m_r = rhs & (s > head)
    m_star = rhs & (s <= tail)
    m_fan = rhs & ~m_r & ~m_star
    rho[m_r], u[m_r], p[m_r] = rho_r, u_r, p_r
    rho[m_star], u[m_star], p[m_star] = float(w["rho_star_r"]), u_s, p_s
    if np.any(m_fan):
        sf = s[m_fan]
        base = 2.0 / (g_r + 1.0) - (g_r - 1.0) / ((g_r + 1.0) * c_r) * (u_r - sf)
        rho[m_fan] = rho_r * base ** (2.0 / (g_r - 1.0))
        u[m_fan] = 2.0 / (g_r + 1.0) * (-c_r + 0.5 * (g_r - 1.0) * u_r + sf)
        p[m_fan] = p_r * base ** (2.0 * g_r / (g_r - 1.0))

    e = np.asarray(p / ((np.where(lhs, g_l, g_r) - 1.0) * rho))
    return rho, u, p, e


def sod_exact(
    x: np.ndarray | float, t: float, x0: float = 0.5, gamma: float = 1.4
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Exact solution of the Sod (1978) shock tube.

    Left state ``(rho, u, p) = (1, 0, 1)``, right state ``(0.125, 0, 0.1)``,
    diaphragm at ``x0`` (G. A. Sod, J. Comput. Phys. 27 (1978) 1-31; Toro 2009,
    table 4.2, test 1). Returns ``(rho, u, p, e)`` as in :func:`riemann_sample`.
    """
    return riemann_sample(x, t, x0=x0, left=SOD_LEFT, right=SOD_RIGHT, gamma=gamma)
