"""Plane Chapman-Jouguet detonation with a Taylor wave in a polytropic gas.

Model: programmed burn of an explosive initially at rest with density ``rho0``
and zero pressure, initiated at ``t = 0`` on the plane ``x = 0`` and running in
the ``+x`` direction at the constant speed ``D``. The detonation products are a
polytropic gas ``p = (gamma - 1) rho e`` whose specific internal energy ``e``
includes the released heat of reaction ``Q`` (the unreacted explosive has
``e = 0``).

Chapman-Jouguet state in the strong-detonation limit (initial pressure
neglected), from the Rankine-Hugoniot relations with the sonic condition
``D = u_CJ + c_CJ``:

    P_CJ = rho0 D^2/(gamma+1),   u_CJ = D/(gamma+1),
    rho_CJ = rho0 (gamma+1)/gamma,   c_CJ = gamma D/(gamma+1),
    Q = D^2/(2 (gamma^2 - 1)).

Behind the front the flow is the centred simple (Taylor) rarefaction wave
``u + c = x/t`` on which the Riemann invariant ``u - 2c/(gamma-1)`` is uniform
(equal to ``-D/(gamma-1)``):

    u = (2 xi - D)/(gamma+1),   c = ((gamma-1) xi + D)/(gamma+1),   xi = x/t,
    P = P_CJ (c/c_CJ)^(2 gamma/(gamma-1)),   rho = rho_CJ (c/c_CJ)^(2/(gamma-1)).

With a rigid wall at ``x = 0`` the wave ends at ``xi = D/2`` (where ``u = 0``)
and a uniform state at rest fills ``0 <= xi < D/2``. With a free surface at
``x = 0`` the wave continues to its vacuum tail ``xi = -D/(gamma-1)``.

References
----------
* G. I. Taylor, "The dynamics of the combustion products behind plane and
  spherical detonation fronts in explosives", Proc. R. Soc. Lond. A 200 (1950)
  235-247.
* W. Fickett and W. C. Davis, *Detonation*, University of California Press
  (1979), chapter 2 (simple theory: CJ state and the Taylor wave).
* Ya. B. Zel'dovich and Yu. P. Raizer, *Physics of Shock Waves and
  High-Temperature Hydrodynamic Phenomena*, Academic Press (1966/67),
  chapter I (simple waves, escape velocity into vacuum).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["PolytropicCJ"]


@dataclass(frozen=True)
class PolytropicCJ:
    """Plane CJ detonation in a polytropic products gas (strong-detonation limit).

    Parameters
    ----------
    rho0:
        Density of the unreacted explosive (at rest, zero pressure).
    D:
        Detonation speed.
    gamma:
        Polytropic exponent of the detonation products (``> 1``).

    See the module docstring for the formulas and references (Taylor 1950;
    Fickett and Davis 1979, ch. 2).
    """

    rho0: float
    D: float
    gamma: float

    def __post_init__(self) -> None:
        if not (self.rho0 > 0.0):
            raise ValueError(f"rho0 must be > 0, got {self.rho0}")
        if not (self.D > 0.0):
            raise ValueError(f"D must be > 0, got {self.D}")
        if not (self.gamma > 1.0):
            raise ValueError(f"gamma must be > 1, got {self.gamma}")

    @classmethod
    def from_cj_state(cls, rho0: float, D: float, p_cj: float) -> PolytropicCJ:
        """Build the model from a measured CJ pressure: ``gamma = rho0 D^2/P_CJ - 1``.

        This inverts ``P_CJ = rho0 D^2/(gamma+1)`` (Fickett and Davis 1979, ch. 2).
        """
        if not (p_cj > 0.0):
            raise ValueError(f"p_cj must be > 0, got {p_cj}")
        gamma = rho0 * D * D / p_cj - 1.0
        if not (gamma > 1.0):
            raise ValueError(
                f"rho0 D^2 / p_cj - 1 = {gamma} <= 1: no polytropic CJ state for these data"
            )
        return cls(float(rho0), float(D), float(gamma))

    # ------------------------------------------------------------------ CJ state
    @property
    def p_cj(self) -> float:
        """CJ pressure ``rho0 D^2/(gamma+1)``."""
        return self.rho0 * self.D**2 / (self.gamma + 1.0)

    @property
    def u_cj(self) -> float:
        """CJ particle velocity ``D/(gamma+1)``."""
        return self.D / (self.gamma + 1.0)

    @property
    def rho_cj(self) -> float:
        """CJ density ``rho0 (gamma+1)/gamma``."""
        return self.rho0 * (self.gamma + 1.0) / self.gamma

    @property
    def c_cj(self) -> float:
        """CJ sound speed ``gamma D/(gamma+1)`` (so that ``D = u_CJ + c_CJ``)."""
        return self.gamma * self.D / (self.gamma + 1.0)

    @property
    def e_cj(self) -> float:
        """CJ specific internal energy ``P_CJ/((gamma-1) rho_CJ)`` (equals ``Q + u_CJ^2/2``)."""
        return self.p_cj / ((self.gamma - 1.0) * self.rho_cj)

    @property
    def q(self) -> float:
        """Heat of reaction per unit mass ``D^2/(2 (gamma^2 - 1))``."""
        return self.D**2 / (2.0 * (self.gamma**2 - 1.0))

    # ---------------------------------------------------------------- Taylor wave
    def _taylor(self, c: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Isentropic products state ``(rho, p, e)`` at sound speed ``c`` (CJ isentrope)."""
        g = self.gamma
        ratio = c / self.c_cj
        rho = self.rho_cj * ratio ** (2.0 / (g - 1.0))
        p = self.p_cj * ratio ** (2.0 * g / (g - 1.0))
        e = c * c / (g * (g - 1.0))  # = p/((g-1) rho) since c^2 = g p/rho
        return rho, p, e

    def wall_pressure(self) -> float:
        """Pressure of the uniform state at rest next to a rigid wall at ``x = 0``.

        ``c = D/2`` there, so ``P = P_CJ ((gamma+1)/(2 gamma))^(2 gamma/(gamma-1))``.
        """
        g = self.gamma
        return self.p_cj * ((g + 1.0) / (2.0 * g)) ** (2.0 * g / (g - 1.0))

    def wall_density(self) -> float:
        """Density of the uniform state at rest next to a rigid wall at ``x = 0``."""
        g = self.gamma
        return self.rho_cj * ((g + 1.0) / (2.0 * g)) ** (2.0 / (g - 1.0))

    def free_surface_pressure(self) -> float:
        """Taylor-wave pressure at the original free-surface plane ``x = 0``.

        ``xi = 0`` gives ``c = D/(gamma+1) = c_CJ/gamma``, so
        ``P = P_CJ gamma^(-2 gamma/(gamma-1))``.
        """
        g = self.gamma
        return self.p_cj * g ** (-2.0 * g / (g - 1.0))

    def escape_velocity(self) -> float:
        """Velocity of the vacuum tail for a free surface: ``-D/(gamma-1)``."""
        return -self.D / (self.gamma - 1.0)

    def profile(
        self, x: np.ndarray | float, t: float, boundary: str = "wall"
    ) -> dict[str, np.ndarray]:
        """Exact state at positions ``x`` (measured from the initiation plane) at time ``t``.

        Parameters
        ----------
        x:
            Positions (any shape). For ``boundary="wall"`` they must satisfy
            ``x >= 0``; for ``boundary="free"`` negative ``x`` is the region
            into which the products expand.
        t:
            Time since initiation (``> 0``).
        boundary:
            ``"wall"`` (rigid wall at ``x = 0``) or ``"free"`` (free surface at
            ``x = 0``, vacuum behind it).

        Returns
        -------
        dict with arrays ``rho``, ``u``, ``p``, ``e`` (``e = p/((gamma-1) rho)``
        behind the front, ``0`` in the unreacted explosive ahead of it
        (``x/t > D``, state ``rho0``, ``u = 0``, ``p = 0``)). In the vacuum
        (``x/t < -D/(gamma-1)``, free case) ``rho = p = e = 0`` and ``u`` is set
        to ``0`` by convention.
        """
        if not (t > 0.0):
            raise ValueError(f"t must be > 0, got {t}")
        if boundary not in ("wall", "free"):
            raise ValueError(f"boundary must be 'wall' or 'free', got {boundary!r}")
        x = np.asarray(x, dtype=float)
        g, d = self.gamma, self.D
        xi = x / t

        if boundary == "wall":
            if np.any(x < 0.0):
                raise ValueError("wall case: the domain is x >= 0")
            xi_tail = 0.5 * d
        else:
            xi_tail = self.escape_velocity()

        ahead = xi > d
        behind = xi < xi_tail  # wall: uniform state at rest; free: vacuum

        xi_w = np.clip(xi, xi_tail, d)
        u = (2.0 * xi_w - d) / (g + 1.0)
        c = ((g - 1.0) * xi_w + d) / (g + 1.0)
        rho, p, e = self._taylor(c)

        if boundary == "wall":
            # xi clipped to D/2 already gives c = D/2 and u = 0 in the plateau
            u = np.where(behind, 0.0, u)
        else:
            rho = np.where(behind, 0.0, rho)
            p = np.where(behind, 0.0, p)
            e = np.where(behind, 0.0, e)
            u = np.where(behind, 0.0, u)

        rho = np.where(ahead, self.rho0, rho)
        u = np.where(ahead, 0.0, u)
        p = np.where(ahead, 0.0, p)
        e = np.where(ahead, 0.0, e)
        return {"rho": rho, "u": u, "p": p, "e": e}
