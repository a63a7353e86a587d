"""Problem 1 (plane CJ detonation) measured against its exact solution (docs/method.md §7).

Figures of merit of one snapshot at time t:
- ``front_half`` / ``front_075``: leading-edge positions where the column-averaged pressure
  crosses P_CJ/2 and 0.75 P_CJ, and their relative errors against D t.  P_CJ/2 is about the
  pressure of a freshly burnt particle, so it mostly tests the lighting schedule; 0.75 P_CJ
  tests the flow behind it;
- ``peak_ratio``: peak pressure / P_CJ (instant release leaves a shelf below the CJ spike);
- ``plateau`` (wall): mean p over x < 0.4 D t, against the exact 8.0685 GPa;
- ``p_surface`` (free surface): p at the original surface x = 0, against the exact 1.0237 GPa;
- ``l1_p``: L1 pressure error over [0, D t] against the CJ + Taylor-wave solution.
"""

from __future__ import annotations

import numpy as np

from ..reference.cj import PolytropicCJ
from .profiles import column_profile, l1_error, leading_crossing

#: the paper's problem 1 explosive (docs/method.md §7): rho0, D, gamma of the products
P1_CJ = PolytropicCJ(1.9, 7.53, 2.963158)


def measure(snap, dx: float, boundary: str = "wall", cj: PolytropicCJ = P1_CJ) -> dict:
    """Figures of merit of a problem 1 snapshot (see the module docstring)."""
    t = snap.t
    xc, pc = column_profile(snap.x[:, 0], snap.p, dx)
    dt_ = cj.D * t
    exact = cj.profile(np.maximum(xc, 0.0) if boundary == "wall" else xc, t, boundary)["p"]
    out = {
        "t": t, "dx": dx, "boundary": boundary, "D_t": dt_,
        "front_half": leading_crossing(xc, pc, 0.5 * cj.p_cj),
        "front_075": leading_crossing(xc, pc, 0.75 * cj.p_cj),
        "peak_ratio": float(pc.max() / cj.p_cj),
        "l1_p": l1_error(xc, pc, exact, 0.0, dt_),
        "l1_p_rel": l1_error(xc, pc, exact, 0.0, dt_) / cj.p_cj,
    }
    out["front_half_err"] = out["front_half"] / dt_ - 1.0
    out["front_075_err"] = out["front_075"] / dt_ - 1.0
    if boundary == "wall":
        m = xc < 0.4 * dt_
        out["plateau"] = float(pc[m].mean())
        out["plateau_exact"] = cj.wall_pressure()
        out["plateau_err"] = out["plateau"] / cj.wall_pressure() - 1.0
    else:
        out["p_surface"] = float(np.interp(0.0, xc, pc))
        out["p_surface_exact"] = cj.free_surface_pressure()
        out["p_surface_err"] = out["p_surface"] / cj.free_surface_pressure() - 1.0
    return out


def profiles(snap, dx: float, boundary: str = "wall", cj: PolytropicCJ = P1_CJ):
    """(x, p, p_exact) column profile of a snapshot and the exact pressure at the same x."""
    xc, pc = column_profile(snap.x[:, 0], snap.p, dx)
    xe = np.maximum(xc, 0.0) if boundary == "wall" else xc
    return xc, pc, cj.profile(xe, snap.t, boundary)["p"]
