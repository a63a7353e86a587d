"""MK-R: our reconstruction [rec] of the Morozov-Karpenko shock-sensitivity kinetics.

Reference (not obtained): V. G. Morozov, I. I. Karpenko et al., Khim. Fiz. 14 (2-3), 32 (1995).
Neither its equations nor its parameters could be found (docs/method.md §4.1); everything here is
our reconstruction, built to have the property the paper uses the model for: the reaction is
governed by the state at the shock front, so a weak or decaying shock leaves unreacted HE.

Per HE particle: W, the front pressure P_f and the shock arrival time.
- Front memory: a particle is shocked when its EOS pressure (the artificial viscosity is not
  part of it, so viscous spikes are not recorded) first exceeds P_trig while it is being
  compressed; P_f is the largest pressure seen within a window of the arrival, then frozen.
  The window is max(tau_f, RISE_H h / c): a captured shock rises over about RISE_H = 4
  smoothing lengths, so on a coarse lattice (h / c > tau_f / 4) the window stretches to the
  numerical rise time and P_f is the shock's pressure, not a point on its ramp.  At the
  resolutions of the calibrations (dx <= 0.04 mm) the window is tau_f.
- Hot spots: N(P_f) = N0 ((P_f - P*)/P_ref)^m for P_f > P*, else 0 (no reaction at all).
- Growth of burning hot spots (Avrami overlap), W = exp(-s^3),
  ds/dt = k ((P_f - P*)/P_ref)^(m/3) (P/P_ref)^nu,  k = (4 pi N0/3)^(1/3) u0,
  so dW/dt = -3 s^2 W ds/dt with s = (-ln W)^(1/3): the rate depends on (W, P, P_f) only.
- Completion for small W: dW/dt -= G_c W^(2/3) (P/P_ref)^z while W < W_c.
A sustained shock P gives a run time t* ~ ((P - P*)/P_ref)^(-m/3) P^(-nu): the Pop-plot slope
is about -(m/3 + nu).  The constants are calibrated once per explosive to a Pop plot
(``detsph calibrate``), never per problem.
Parameter vector: the keys of ``PARAMS`` in order.
"""

from __future__ import annotations

import math

from ..jit import njit

NAME = "mk"
PARAMS: dict[str, str | None] = {
    "P_star": "pressure", "P_ref": "pressure", "m": None, "nu": None, "k": None,
    "G_c": None, "z": None, "W_c": None, "P_trig": "pressure", "tau_f": "time",
}
#: named indices into the parameter vector (the order of PARAMS)
P_STAR, P_REF, M, NU, K, G_C, Z, W_C, P_TRIG, TAU_F = (list(PARAMS).index(k) for k in PARAMS)
#: a captured shock's rise, in smoothing lengths (the front-memory window, ``memory``)
RISE_H = 4.0


def check(params: dict[str, float]) -> str | None:
    for k in ("P_ref", "m", "k", "tau_f"):
        if not params[k] > 0:
            return f"{k} must be > 0, got {params[k]}"
    if params["P_star"] < 0 or params["G_c"] < 0 or params["P_trig"] < 0:
        return "P_star, G_c and P_trig must be >= 0"
    if not 0.0 <= params["W_c"] <= 1.0:
        return f"W_c must lie in [0, 1], got {params['W_c']}"
    return None


@njit(inline="always")
def rate(W, P, rho_r, P_front, t_since_shock, par):
    """dW/dt (<= 0) of one particle; zero for an unshocked particle or below P*."""
    if W <= 0.0 or not t_since_shock >= 0.0 or P_front <= par[P_STAR] or P <= 0.0:
        return 0.0
    pref = par[P_REF]
    s = (-math.log(W)) ** (1.0 / 3.0) if W < 1.0 else 0.0
    dsdt = par[K] * ((P_front - par[P_STAR]) / pref) ** (par[M] / 3.0) * (P / pref) ** par[NU]
    # d/dt exp(-s^3) = -3 s^2 W ds/dt; at s = 0 seed the growth: s^2 -> its value after one
    # unit of s (the Avrami start is s^3 = (k t)^3, so W = exp(-(k t)^3) from the arrival)
    r = -3.0 * s * s * W * dsdt
    if s == 0.0:
        r = -1e-12
    if W < par[W_C]:
        r -= par[G_C] * W ** (2.0 / 3.0) * (P / pref) ** par[Z]
    return r


@njit(inline="always")
def memory(P, drho, t, P_front, t_shock, par, window):
    """Updated (P_front, t_shock) of one particle after a step ending at time t; ``window``
    is its memory window, max(tau_f, RISE_H h / c) (see the module docstring)."""
    if not math.isfinite(t_shock):
        if P > par[P_TRIG] and drho > 0.0:
            return P, t
        return P_front, t_shock
    if t - t_shock <= max(par[TAU_F], window) and P > P_front:
        return P, t_shock
    return P_front, t_shock
