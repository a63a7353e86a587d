"""Sod's shock tube (docs/method.md §8) as a 2D strip against the exact Riemann solution
(``detsph.reference.riemann``, Toro ch. 4): L1 errors of rho, u, p below bounds and falling with
resolution.

Setup: equal spacing (particle masses in the ratio 8), 4 rows periodic in y, walls at the ends,
alpha = 1, beta = 2, h = 1.33 dx; variable h (the rarefaction expands the gas by 2.35x, which a
fixed h under-resolves) and the smoothed initial density (with a sharp 8:1 jump the light
particles at the contact are ejected by the momentum equation (3); see
``hydro.classic.shepard_density``).  Measured L1 over 0.1 <= x <= 0.9 at t = 0.2:
n = 100: rho 0.0129, u 0.0207, p 0.0148; n = 200: 0.0081, 0.0143, 0.0100;
n = 400: 0.0080, 0.0130, 0.0090.  The density error levels off near 0.008 from n = 200: it is
the contact blip, a few h wide, left by the initial smoothing.
"""

import pytest

from detsph.workflows.verify import sod_sph

BOUNDS = {100: {"rho": 0.015, "u": 0.024, "p": 0.017},
          200: {"rho": 0.0095, "u": 0.016, "p": 0.0115},
          400: {"rho": 0.0090, "u": 0.0145, "p": 0.010}}


@pytest.fixture(scope="module")
def errors():
    return {n: sod_sph(n) for n in BOUNDS}


def test_sod_l1_below_bounds(errors):
    for n, bounds in BOUNDS.items():
        for name, bound in bounds.items():
            assert errors[n][name] < bound, (n, name, errors[n][name])
        assert abs(errors[n]["energy"]) < 1e-4


def test_sod_errors_fall_with_resolution(errors):
    for name in ("rho", "u", "p"):
        e = [errors[n][name] for n in sorted(BOUNDS)]
        assert e[0] > e[1] > e[2], (name, e)
