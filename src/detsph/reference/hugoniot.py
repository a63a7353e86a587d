"""Shock Hugoniots and Chapman-Jouguet states of any detsph EOS.

All functions take the EOS as plain callables ``pressure(rho, e)`` (and ``sound_speed(rho, e)``)
in internal units (g/cm^3, kJ/g, GPa, km/s); :func:`eos_functions` makes them from a
:class:`detsph.materials.Material` (without its tension floor).

Rankine-Hugoniot relations for a steady shock (or detonation) into the state (rho0, p0, e0) at
rest, with D the front speed, u the particle velocity behind it and eta = 1 - rho0/rho:

    mass      rho0 D = rho (D - u)           ->  eta = u/D,
    momentum  p - p0 = rho0 D u,
    energy    e - e0 = (p + p0)/2 (1/rho0 - 1/rho) + q,

q being the heat released in the front (q = 0 for an inert shock).  Rayleigh line:
D^2 = (p - p0)/(rho0^2 (1/rho0 - 1/rho)).  The Chapman-Jouguet state is the point of the
products' (q > 0) Hugoniot where the Rayleigh line is tangent to it, i.e. the minimum of D
over the Hugoniot; there the flow behind the front is sonic, D = u + c (Fickett and Davis,
*Detonation*, 1979, ch. 2).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .. import eos
from ..solver.tables import eos_vector

__all__ = [
    "CJState",
    "ShockState",
    "cj_state",
    "eos_functions",
    "find_root",
    "hugoniot_pressure",
    "shock_state",
]

Fn = Callable[[float, float], float]


@dataclass(frozen=True)
class ShockState:
    """State behind a shock (or detonation) front: speed D, particle velocity u, rho, p, e."""

    D: float
    u: float
    rho: float
    p: float
    e: float


@dataclass(frozen=True)
class CJState(ShockState):
    """Chapman-Jouguet state; c is the products' sound speed there (D = u + c when consistent)."""

    c: float = math.nan


def eos_functions(material) -> tuple[Fn, Fn]:
    """Scalar ``pressure(rho, e)`` and ``sound_speed(rho, e)`` of a material's EOS (no floor)."""
    mod = eos.MODULES[eos.KINDS[material.eos]]
    par = eos_vector(material)

    def pressure(rho: float, e: float) -> float:
        return float(mod.pressure(float(rho), float(e), par))

    def sound_speed(rho: float, e: float) -> float:
        return float(mod.sound_speed(float(rho), float(e), par))

    return pressure, sound_speed


def find_root(f: Callable[[float], float], a: float, b: float, fa: float | None = None,
               fb: float | None = None, xtol: float = 1e-14, maxiter: int = 200) -> float:
    """A root of f in the bracket [a, b] (f(a) f(b) <= 0): regula falsi, Illinois variant."""
    fa = f(a) if fa is None else fa
    fb = f(b) if fb is None else fb
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    if fa * fb > 0.0:
        raise ValueError(f"root not bracketed: f({a}) = {fa}, f({b}) = {fb}")
    side = 0
    for _ in range(maxiter):
        x = (a * fb - b * fa) / (fb - fa)
        fx = f(x)
        if fx == 0.0 or abs(b - a) <= xtol * (1.0 + abs(x)):
            return x
        if fx * fb < 0.0:
            a, fa = b, fb
            b, fb = x, fx
            side = 0
        else:
            b, fb = x, fx
            if side == 1:
                fa *= 0.5
            side = 1
    return x


def shock_state(pressure: Fn, rho0: float, u: float, e0: float = 0.0,
                p0: float = 0.0) -> ShockState:
    """Shock with particle velocity u > 0 into (rho0, p0, e0) at rest, on the EOS ``pressure``.

    Solves pressure(rho, e) = p on the Rayleigh line, with p = p0 + rho0 u^2/eta,
    e = e0 + (p + p0) eta/(2 rho0), for the compression eta = u/D in (0, 1).
    """
    if not u > 0.0:
        raise ValueError(f"particle velocity must be > 0, got {u}")

    def rh(eta: float) -> tuple[float, float]:
        p = p0 + rho0 * u * u / eta
        return p, e0 + (p + p0) * eta / (2.0 * rho0)

    def f(eta: float) -> float:
        p, e = rh(eta)
        return pressure(rho0 / (1.0 - eta), e) - p

    lo = 1e-6
    flo = f(lo)
    for hi in np.linspace(0.02, 0.98, 49):
        fhi = f(hi)
        if flo * fhi <= 0.0:
            break
        lo, flo = hi, fhi
    else:
        raise ValueError(f"no shock state found for u = {u}")
    eta = float(find_root(f, float(lo), float(hi), float(flo), float(fhi)))
    p, e = rh(eta)
    return ShockState(D=u / eta, u=float(u), rho=rho0 / (1.0 - eta), p=p, e=e)


def hugoniot_pressure(pressure: Fn, rho0: float, rho: float, q: float = 0.0, e0: float = 0.0,
                      p0: float = 0.0) -> tuple[float, float]:
    """Pressure and energy on the Hugoniot from (rho0, p0, e0) with heat q, at density rho."""
    dv = 1.0 / rho0 - 1.0 / rho

    def energy(p: float) -> float:
        return e0 + q + 0.5 * (p + p0) * dv

    def g(p: float) -> float:
        return pressure(rho, energy(p)) - p

    lo, glo = p0, g(p0)
    step = max(1.0, abs(p0))
    hi, ghi = lo + step, g(lo + step)
    while glo * ghi > 0.0:
        step *= 2.0
        if step > 1e7:
            raise ValueError(f"no Hugoniot state at rho = {rho}")
        lo, glo = hi, ghi
        hi, ghi = lo + step, g(lo + step)
    p = float(find_root(g, lo, hi, glo, ghi))
    return p, float(energy(p))


def cj_state(pressure: Fn, sound_speed: Fn | None, rho0: float, q: float, e0: float = 0.0,
             p0: float = 0.0, eta_max: float = 0.7) -> CJState:
    """Chapman-Jouguet state: minimum of D over the products' Hugoniot with heat q.

    The products EOS ``pressure`` takes e on the scale where the unreacted state has e0 and the
    products just after the heat release at the same (rho0, p0) have e0 + q.  D is minimised over
    the compression eta = 1 - rho0/rho in (0, eta_max] by a scan and golden-section search.
    """

    def speed(eta: float) -> float:
        rho = rho0 / (1.0 - eta)
        p, _ = hugoniot_pressure(pressure, rho0, rho, q, e0, p0)
        return math.sqrt(max(p - p0, 0.0) / (rho0 * eta))

    etas = np.linspace(1e-3, eta_max, 141)
    ds = np.array([speed(x) for x in etas])
    i = int(np.argmin(ds))
    if i == 0 or i == etas.size - 1:
        raise ValueError("the CJ point is not inside the scanned compressions")
    a, b = float(etas[i - 1]), float(etas[i + 1])
    k = (math.sqrt(5.0) - 1.0) / 2.0
    x1, x2 = b - k * (b - a), a + k * (b - a)
    f1, f2 = speed(x1), speed(x2)
    while b - a > 1e-11:
        if f1 < f2:
            b, x2, f2 = x2, x1, f1
            x1 = b - k * (b - a)
            f1 = speed(x1)
        else:
            a, x1, f1 = x1, x2, f2
            x2 = a + k * (b - a)
            f2 = speed(x2)
    eta = float(0.5 * (a + b))
    rho = rho0 / (1.0 - eta)
    p, e = hugoniot_pressure(pressure, rho0, rho, q, e0, p0)
    d = math.sqrt((p - p0) / (rho0 * eta))
    c = float(sound_speed(rho, e)) if sound_speed is not None else math.nan
    return CJState(D=d, u=d * eta, rho=rho, p=p, e=e, c=c)
