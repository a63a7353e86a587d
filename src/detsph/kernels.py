"""Smoothing kernels as pure scalar @njit functions.

The paper's kernel (docs/method.md §2) is the 2D cubic B-spline with support 2h,
R = r / h:

    W = 1/(0.7 pi h^2) { 1 - 1.5 R^2 + 0.75 R^3   (0 <= R <= 1)
                         0.25 (2 - R)^3           (1 <= R <= 2)
                         0                        (R > 2) }

and grad_i W_ik = W'(r) (r_i - r_k) / |r_i - r_k|.  ``w_cubic`` and ``dw_cubic`` give W and
dW/dr; with a per-particle h the pair uses the symmetrised kernel
W_ik = (W(r, h_i) + W(r, h_k)) / 2 (``dw_sym``).  The pair loop uses ``dw_sym_inv``, the same
derivative from the inverse smoothing lengths 1/h (kept per particle, so a pair needs no
division for its kernel).
"""

from __future__ import annotations

import math

from .jit import njit

#: kernel support radius in units of h
SUPPORT = 2.0
_SIGMA2D = 1.0 / (0.7 * math.pi)


@njit(inline="always")
def w_cubic(r: float, h: float) -> float:
    """Cubic B-spline W(r, h) in 2D (paper, docs/method.md §2)."""
    q = r / h
    s = _SIGMA2D / (h * h)
    if q < 1.0:
        return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    if q < 2.0:
        t = 2.0 - q
        return s * 0.25 * t * t * t
    return 0.0


@njit(inline="always")
def dw_cubic(r: float, h: float) -> float:
    """dW/dr of the 2D cubic B-spline (negative inside the support)."""
    return dw_cubic_inv(r, 1.0 / h)


@njit(inline="always")
def dw_sym(r: float, hi: float, hj: float) -> float:
    """dW/dr of the symmetrised kernel (W(r,h_i) + W(r,h_j))/2; one evaluation if h_i == h_j."""
    return dw_sym_inv(r, 1.0 / hi, 1.0 / hj)


@njit(inline="always")
def w_sym(r: float, hi: float, hj: float) -> float:
    """Symmetrised kernel value (W(r,h_i) + W(r,h_j))/2."""
    if hi == hj:
        return w_cubic(r, hi)
    return 0.5 * (w_cubic(r, hi) + w_cubic(r, hj))


@njit(inline="always")
def dw_cubic_inv(r: float, hinv: float) -> float:
    """dW/dr of the 2D cubic B-spline from 1/h."""
    return dw_cubic_scaled(r, hinv, kernel_scale(hinv))


@njit(inline="always")
def dw_sym_inv(r: float, hinv_i: float, hinv_j: float) -> float:
    """``dw_sym`` from the inverse smoothing lengths."""
    if hinv_i == hinv_j:
        return dw_cubic_inv(r, hinv_i)
    return 0.5 * (dw_cubic_inv(r, hinv_i) + dw_cubic_inv(r, hinv_j))


@njit(inline="always")
def kernel_scale(hinv: float) -> float:
    """The 2D normalisation over h^3 of dW/dr, sigma / h^3 (``dw_cubic_inv``'s s, the same
    bits), kept per particle by the pair loop's record."""
    return _SIGMA2D * hinv * hinv * hinv


@njit(inline="always")
def dw_cubic_scaled(r: float, hinv: float, s: float) -> float:
    """dW/dr of the 2D cubic B-spline from 1/h and s = ``kernel_scale(1/h)``."""
    q = r * hinv
    if q < 1.0:
        return s * (-3.0 * q + 2.25 * q * q)
    if q < 2.0:
        t = 2.0 - q
        return -s * 0.75 * t * t
    return 0.0


@njit(inline="always")
def dw_sym_scaled(r: float, hinv_i: float, hinv_j: float, s_i: float, s_j: float) -> float:
    """``dw_sym_inv`` given also s = ``kernel_scale`` of both particles: the same bits with
    three multiplications fewer a pair."""
    if hinv_i == hinv_j:
        return dw_cubic_scaled(r, hinv_i, s_i)
    return 0.5 * (dw_cubic_scaled(r, hinv_i, s_i) + dw_cubic_scaled(r, hinv_j, s_j))
