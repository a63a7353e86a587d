"""Noh's implosion and the Sedov-Taylor blast wave (docs/method.md §8): the exact solutions
(``detsph.reference.noh``, ``detsph.reference.sedov``) checked against conservation laws, then
small 2D SPH runs measured against them.

Exact solutions: Noh (1987) mass balance and jump conditions; Sedov energy and mass integrals,
Rankine-Hugoniot jumps at the shock, the cylindrical Euler equations satisfied between the
centre and the shock, and the energy constant alpha against Kamm and Timmes (2007),
LA-UR-07-2849: 0.9840 for j = 2 and 0.8511 for j = 3 (gamma = 1.4).

SPH runs: a quarter plane with symmetry planes on x = 0 and y = 0, the particles of a quarter
disc r < L (the outer edge is free), alpha = 1, beta = 2.  Profiles are means over shells
|x| in bins of width dx (``column_profile`` of the radius).

Noh (gamma 5/3, rho0 = 1, u = -x/|x|, p = 0; h = 1.33 dx, fixed h; L = 1; t = 0.6, exact
r_s = 0.2, post-shock rho = 16): the plateau is the mean rho over the bins in [0.3, 0.8] r_s
(outside most of the wall-heating density deficit at the centre), the shock the outermost
crossing of rho = (16 + 4)/2 = 10 (4 is the exact pre-shock density at r_s).  Measured:
n = 40 (dx = 0.025): plateau 11.66, shock 0.2237, pre-shock rho within 1.3% of 1 + t/r on
[1.5, 1.75] r_s; n = 60: 13.55, 0.2178, 0.34% (n = 80, not run here: 14.16, 0.2139).  The shock
runs ahead because the centre is under-dense (mass conservation).

Sedov (gamma 1.4, rho0 = 1, E0 = 1 per unit length: E0/4 on the quarter; L = 0.4; t = 0.1,
exact r_s = 0.3175, post-shock rho = 6): E0/4 is deposited as internal energy with Gaussian
weights exp(-(r/sigma)^2), sigma = 0.03 (about r_s/10), over r < 3 sigma; h = 2 dx, fixed h,
paper continuity.  The shock is the outermost crossing of the half maximum (1 + max rho)/2,
the L1 error the mean |rho - rho_exact| over r in [0, r_s].  Measured: n = 40 (dx = 0.01):
shock 0.3209, peak 3.095, L1 0.1839; n = 60: 0.3170, 3.694, 0.1676 (n = 80, not run here:
0.3155, 3.98, 0.119).
Why this set-up: SPH with the energy equation (4) and the continuity density (2) traps part of
the blast energy as heat in the hot central particles (their density stops falling once their
neighbours leave the kernel: it freezes near 0.26 with h = 1.33 dx and 0.11 with h = 2 dx, where
the exact density tends to 0), and the trapped fraction grows as the deposit narrows.  Measured
at t = 0.1: with h = 1.33 dx the shock lags by 5-14% (sigma = 1.5-5 dx, fixed h, or variable h
with the volume continuity; variable h with the paper continuity drives the central densities
negative within a hundred steps); with h = 2 dx and sigma = 3 dx the shock is at 0.3209, 0.3119
and 0.3041 for n = 40, 60, 80, i.e. it moves away from the exact radius as the deposit shrinks
(the kinetic energy, 0.21 E0 in the exact solution, is 0.12-0.16 E0).  A deposit of fixed
physical width, small against r_s, is a well-posed problem whose SPH solution converges towards
the point blast.

The runs use one numba thread (the pair loops of a few thousand particles are dominated by the
thread start-up on a shared machine); the previous thread count is restored afterwards.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from detsph.reference.noh import noh_exact, noh_post_shock_density, noh_shock_radius
from detsph.reference.sedov import sedov_alpha, sedov_exact, sedov_shock_radius, sedov_xi0
from detsph.workflows.verify import SEDOV_T, noh_sph, sedov_sph

NOH_BOUNDS = {40: {"plateau": 4.6, "shock": 0.027}, 60: {"plateau": 2.7, "shock": 0.020}}
SEDOV_BOUNDS = {40: {"shock": 0.006, "peak": 2.9, "l1": 0.20},
                60: {"shock": 0.003, "peak": 3.5, "l1": 0.185}}


def _quad(f, a: float, b: float, nodes: int = 64) -> float:
    """Gauss-Legendre quadrature of a vectorised f over [a, b]."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    xm, xr = 0.5 * (a + b), 0.5 * (b - a)
    return float(xr * np.sum(w * f(xm + xr * x)))


# ----------------------------------------------------------------------------- exact: Noh
@pytest.mark.parametrize("j", [1, 2, 3])
@pytest.mark.parametrize("t,R", [(0.6, 0.5), (0.3, 0.15), (1.0, 2.0)])
def test_noh_mass_balance(j, t, R):
    """The mass inside R at time t is the mass that started inside R + u0 t (the gas outside
    the shock falls in at u0 = 1): sigma_j (R + t)^j / j, sigma = 2, 2 pi, 4 pi."""
    sigma = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}[j]
    rs = float(noh_shock_radius(t))
    assert R > rs

    def dens(r):
        return noh_exact(r, t, j=j)["rho"] * sigma * r ** (j - 1)

    mass = _quad(dens, 0.0, rs) + _quad(dens, rs, R)
    expected = sigma * (R + t) ** j / j
    assert abs(mass / expected - 1.0) < 1e-6


def test_noh_states_and_jumps():
    """2D, gamma 5/3: r_s = t/3, rho = 16 and p = 16/3 behind, rho = 1 + t/r ahead; the jump
    conditions (mass, momentum, energy fluxes in the shock frame) hold across r_s."""
    t = 0.6
    rs = float(noh_shock_radius(t))
    assert rs == pytest.approx(0.2, rel=1e-12)
    assert noh_post_shock_density() == pytest.approx(16.0, rel=1e-9)
    s = noh_exact(np.array([0.0, 0.1, rs, 0.3, 1.0]), t)
    np.testing.assert_allclose(s["rho"], [16, 16, 16, 1 + 2, 1 + 0.6], rtol=1e-9)
    np.testing.assert_allclose(s["p"][:3], 16.0 / 3.0, rtol=1e-9)
    np.testing.assert_allclose(s["u"], [0, 0, 0, -1, -1])
    g, D = 5.0 / 3.0, rs / t
    a = noh_exact(np.array([rs * (1 + 1e-12)]), t)
    b = noh_exact(np.array([rs]), t)
    r1, u1, p1, e1 = (float(a[k][0]) for k in ("rho", "u", "p", "e"))
    r2, u2, p2, e2 = (float(b[k][0]) for k in ("rho", "u", "p", "e"))
    w1, w2 = u1 - D, u2 - D
    assert r1 * w1 == pytest.approx(r2 * w2, rel=1e-9)
    assert r1 * w1 ** 2 + p1 == pytest.approx(r2 * w2 ** 2 + p2, rel=1e-9)
    assert e1 + p1 / r1 + 0.5 * w1 ** 2 == pytest.approx(e2 + p2 / r2 + 0.5 * w2 ** 2, rel=1e-9)
    assert p2 == pytest.approx((g - 1) * r2 * e2, rel=1e-12)
    assert noh_exact(np.array([0.0, 1.0]), 0.0)["rho"].tolist() == [1.0, 1.0]


# ----------------------------------------------------------------------------- exact: Sedov
def test_sedov_alpha_against_kamm_timmes():
    """alpha = 0.9840 (j = 2) and 0.8511 (j = 3) for gamma = 1.4 (Kamm and Timmes 2007);
    computed: 0.984074 and 0.851072, xi0 = 1.00402 and 1.03278 (Taylor's 1.033)."""
    assert sedov_alpha(1.4, 2) == pytest.approx(0.9840, abs=1.5e-4)
    assert sedov_xi0(1.4, 2) == pytest.approx(1.004, abs=5e-4)
    assert sedov_alpha(1.4, 3) == pytest.approx(0.8511, abs=1e-4)
    assert sedov_xi0(1.4, 3) == pytest.approx(1.033, abs=5e-4)
    # the quadrature has converged
    assert sedov_alpha(1.4, 2, nodes=40) == pytest.approx(sedov_alpha(1.4, 2), rel=1e-12)


@pytest.mark.parametrize("gamma,j", [(1.4, 2), (1.4, 3), (5.0 / 3.0, 2), (1.2, 1)])
def test_sedov_energy_and_mass_integrals(gamma, j):
    """Integrated on a radial grid, the exact solution holds the energy E0 and the swept mass
    rho0 sigma_j r_s^j / j (to 1e-3 and 1e-4 with 4001 trapezoid points)."""
    sigma = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}[j]
    E0, rho0, t = 2.5, 1.3, 0.07
    rs = float(sedov_shock_radius(t, E0, rho0, gamma, j))
    r = np.linspace(0.0, rs, 4001)
    s = sedov_exact(r, t, E0, rho0, gamma, j)
    vol = sigma * r ** (j - 1)

    def trap(y):
        return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(r)))

    energy = trap((0.5 * s["rho"] * s["u"] ** 2 + s["p"] / (gamma - 1)) * vol)
    mass = trap(s["rho"] * vol)
    assert abs(energy / E0 - 1.0) < 1e-3
    assert abs(mass / (rho0 * sigma * rs ** j / j) - 1.0) < 1e-4


def test_sedov_rankine_hugoniot():
    """Just behind the shock the state is the strong-shock state: mass, momentum and energy
    fluxes in the frame of the shock (speed dr_s/dt by finite differences) match the cold
    ambient gas; rho_2 = 6 rho0 for gamma 1.4; outside the shock the gas is undisturbed."""
    gamma, E0, rho0, t = 1.4, 1.0, 1.0, 0.1
    rs = float(sedov_shock_radius(t, E0, rho0, gamma))
    dt = 1e-6 * t
    U = float(sedov_shock_radius(t + dt, E0) - sedov_shock_radius(t - dt, E0)) / (2 * dt)
    s = sedov_exact(np.array([rs * (1 - 1e-12), rs * 1.001]), t, E0, rho0, gamma)
    r2, u2, p2 = (float(s[k][0]) for k in ("rho", "u", "p"))
    assert r2 == pytest.approx(6.0 * rho0, rel=1e-8)
    w1, w2 = -U, u2 - U
    assert rho0 * w1 == pytest.approx(r2 * w2, rel=1e-7)
    assert rho0 * w1 ** 2 == pytest.approx(r2 * w2 ** 2 + p2, rel=1e-7)
    h2 = gamma / (gamma - 1) * p2 / r2
    assert 0.5 * w1 ** 2 == pytest.approx(h2 + 0.5 * w2 ** 2, rel=1e-7)
    assert (float(s["rho"][1]), float(s["u"][1]), float(s["p"][1])) == (rho0, 0.0, 0.0)


@pytest.mark.parametrize("j", [2, 3])
def test_sedov_solves_euler_equations(j):
    """Between the centre and the shock, the exact rho, u, p satisfy the Euler equations in
    j-dimensional symmetry (continuity, momentum, entropy), by centred differences in r and t."""
    g, E0, t = 1.4, 1.0, 1.0
    rs = float(sedov_shock_radius(t, E0, 1.0, g, j))
    r = np.linspace(0.3, 0.95, 8) * rs
    d = 1e-5

    def at(rr, tt):
        return sedov_exact(rr, tt, E0, 1.0, g, j)

    c, rp, rm, tp, tm = at(r, t), at(r + d, t), at(r - d, t), at(r, t + d), at(r, t - d)

    def ddr(k):
        return (rp[k] - rm[k]) / (2 * d)

    def ddt(k):
        return (tp[k] - tm[k]) / (2 * d)

    def entropy(s):
        return np.log(s["p"]) - g * np.log(s["rho"])

    mass = ddt("rho") + c["u"] * ddr("rho") + c["rho"] * (ddr("u") + (j - 1) * c["u"] / r)
    mom = ddt("u") + c["u"] * ddr("u") + ddr("p") / c["rho"]
    ent = (entropy(tp) - entropy(tm)) / (2 * d) + c["u"] * (entropy(rp) - entropy(rm)) / (2 * d)
    assert np.abs(mass / c["rho"]).max() < 1e-6
    assert np.abs(mom).max() < 1e-6
    assert np.abs(ent).max() < 1e-6


def test_sedov_rejects_bad_input():
    with pytest.raises(ValueError):
        sedov_exact(np.array([0.1]), 0.0, 1.0)
    with pytest.raises(ValueError):
        sedov_alpha(2.0, 2)
    with pytest.raises(ValueError):
        noh_exact(np.array([0.1]), 0.1, j=4)


# ----------------------------------------------------------------------------- SPH runs
@pytest.fixture(scope="module")
def one_thread():
    old = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(old)


@pytest.fixture(scope="module")
def noh(one_thread):
    return {n: noh_sph(n) for n in NOH_BOUNDS}


@pytest.fixture(scope="module")
def sedov(one_thread):
    return {n: sedov_sph(n) for n in SEDOV_BOUNDS}


def test_noh_sph_plateau_and_shock(noh):
    """Post-shock plateau within the bound of 16 (below it: SPH under-compresses), the shock
    within the bound of r_s = 0.2, the pre-shock compression 1 + t/r within 3%, energy
    conserved."""
    for n, b in NOH_BOUNDS.items():
        m = noh[n]
        assert 16.0 - b["plateau"] < m["plateau"] < 16.0, (n, m)
        assert abs(m["shock"] - 0.2) < b["shock"], (n, m)
        assert m["pre_shock"] < 0.03, (n, m)
        assert abs(m["energy"]) < 2e-4, (n, m)


def test_noh_sph_converges(noh):
    """Plateau and shock-radius errors fall from n = 40 to n = 60."""
    lo, hi = noh[40], noh[60]
    assert abs(hi["plateau"] - 16.0) < abs(lo["plateau"] - 16.0)
    assert abs(hi["shock"] - 0.2) < abs(lo["shock"] - 0.2)


def test_sedov_sph_shock_peak_l1(sedov):
    """Shock radius within the bound of the exact 0.3175, the peak density between the bound
    and the exact 6 (SPH spreads the thin shell), the L1 error of rho over r < r_s below the
    bound; the blast energy E0 = 1 conserved."""
    rs = float(sedov_shock_radius(SEDOV_T, 1.0))
    for n, b in SEDOV_BOUNDS.items():
        m = sedov[n]
        assert abs(m["shock"] - rs) < b["shock"], (n, m)
        assert b["peak"] < m["peak"] < 6.0, (n, m)
        assert m["l1"] < b["l1"], (n, m)
        assert abs(m["blast_energy"] - 1.0) < 5e-4, (n, m)


def test_sedov_sph_converges(sedov):
    """L1 error, shock-radius error and peak deficit fall from n = 40 to n = 60."""
    rs = float(sedov_shock_radius(SEDOV_T, 1.0))
    lo, hi = sedov[40], sedov[60]
    assert hi["l1"] < lo["l1"]
    assert abs(hi["shock"] - rs) < abs(lo["shock"] - rs)
    assert hi["peak"] > lo["peak"]
