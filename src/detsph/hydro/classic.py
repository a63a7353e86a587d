"""The paper's SPH equations (docs/method.md §2, eqs. (2)-(4)) as one parallel pair loop.

For every real particle i, summing over its neighbours k (real or ghost):

    drho_i/dt = sum_k m_k (U_i - U_k) . grad_i W_ik                                   (2)
    dU_i/dt   = - sum_k m_k (P_i/rho_i^2 + P_k/rho_k^2 + q_ik) grad_i W_ik             (3)
    dE_i/dt   = 1/2 sum_k m_k (P_i/rho_i^2 + P_k/rho_k^2 + q_ik) (U_i - U_k) . grad_i W_ik (4)

with the Monaghan viscosity q_ik (``detsph.hydro.viscosity``) and the symmetrised cubic B-spline.
The pair terms are antisymmetric, so momentum and total energy are conserved to round-off.
With ``volume_form`` (an option beyond the paper) the continuity equation is
drho_i/dt = rho_i sum_k (m_k/rho_k) (U_i - U_k) . grad_i W_ik, which, unlike (2), does not
weight the velocity divergence by the neighbours' density: (2) makes a light particle next to a
dense material feel the dense side's expansion amplified by rho_k/rho_i, which tears contact
discontinuities apart (measured on Sod: the first light particle's density runs to zero).
The loop is a gather (each i writes only its own rates), so it needs no atomics.  It also
returns the signal speed for the CFL limit: c_i + |U_i| + 1.2 (alpha c_i + beta max_k |mu_ik|)
(Monaghan 1992).
"""

from __future__ import annotations

import math

from ..jit import njit, prange
from ..kernels import SUPPORT, dw_sym, w_sym
from .viscosity import monaghan


@njit(parallel=True)
def rates(n, x, v, rho, prho2, c, h, m, offsets, nbr, alpha, beta, eta2, volume_form,
          pdv_energy, drho, dv, de, vsig):
    """Rates of the first n particles from the state of all (real + ghost) particles.

    Energy: eq. (4), 1/2 sum m_k (P_i/rho_i^2 + P_k/rho_k^2 + q_ik) U_ik . grad W, or with
    ``pdv_energy`` 1/2 sum m_k (2 P_i/rho_i^2 + q_ik) U_ik . grad W (Monaghan 1992, ARAA 30,
    eq. 2.25 form): the same total energy (swap i, k in the double sum), but no pdV work on a
    particle whose own pressure is zero."""
    for i in prange(n):
        xi, yi = x[i, 0], x[i, 1]
        vxi, vyi = v[i, 0], v[i, 1]
        rhoi, ci, hi, pri = rho[i], c[i], h[i], prho2[i]
        sr = 0.0
        ax = 0.0
        ay = 0.0
        se = 0.0
        mumax = 0.0
        for q in range(offsets[i], offsets[i + 1]):
            j = nbr[q]
            dx = xi - x[j, 0]
            dy = yi - x[j, 1]
            r2 = dx * dx + dy * dy
            hj = h[j]
            rc = SUPPORT * max(hi, hj)
            if r2 >= rc * rc or r2 == 0.0:
                continue
            r = math.sqrt(r2)
            dw = dw_sym(r, hi, hj) / r
            gx = dw * dx
            gy = dw * dy
            dvx = vxi - v[j, 0]
            dvy = vyi - v[j, 1]
            vg = dvx * gx + dvy * gy
            qv, mu = monaghan(dvx * dx + dvy * dy, r2, 0.5 * (hi + hj), rhoi, rho[j], ci, c[j],
                              alpha, beta, eta2)
            term = m[j] * (pri + prho2[j] + qv)
            sr += m[j] * vg / rho[j] if volume_form else m[j] * vg
            ax -= term * gx
            ay -= term * gy
            if pdv_energy:
                se += 0.5 * m[j] * (2.0 * pri + qv) * vg
            else:
                se += 0.5 * term * vg
            if -mu > mumax:
                mumax = -mu
        drho[i] = rhoi * sr if volume_form else sr
        dv[i, 0] = ax
        dv[i, 1] = ay
        de[i] = se
        vsig[i] = ci + math.sqrt(vxi * vxi + vyi * vyi) + 1.2 * (alpha * ci + beta * mumax)


@njit(parallel=True)
def shepard_density(n, x, h, m, rho, offsets, nbr, out):
    """Initial density smoothed across material interfaces (an option beyond the paper):

        rho_i = sum_k m_k W_ik / sum_k (m_k / rho_k) W_ik     (self term included)

    the SPH density normalised by the SPH estimate of 1 (Shepard).  Inside a uniform region it
    returns the deck density exactly, and at a free surface too (numerator and denominator miss
    the same neighbours); across a density jump it spreads the jump over the kernel, which the
    continuity equation (2) needs: with a sharp jump the light particles next to a dense
    material are pushed out by P_i/rho_i^2 >> P_k/rho_k^2 and their density runs negative.
    ``rho`` holds the deck densities of all (real + ghost) particles; results go to ``out``."""
    for i in prange(n):
        hi = h[i]
        w0 = w_sym(0.0, hi, hi)
        num = m[i] * w0
        den = m[i] / rho[i] * w0
        for q in range(offsets[i], offsets[i + 1]):
            j = nbr[q]
            dx = x[i, 0] - x[j, 0]
            dy = x[i, 1] - x[j, 1]
            w = w_sym(math.sqrt(dx * dx + dy * dy), hi, h[j])
            num += m[j] * w
            den += m[j] / rho[j] * w
        out[i] = num / den
