"""The relative energy error of a run (``solver.balance``): its scale in each regime."""

import math

from detsph.solver.balance import EnergyBalance


def test_the_drift_is_measured_against_the_initial_energy():
    b = EnergyBalance.start(2.0, 1.0)
    assert math.isclose(b.error(2.0, 1.03), 0.01)


def test_a_release_larger_than_the_initial_energy_becomes_the_scale():
    b = EnergyBalance.start(0.5, 0.5)
    b.add(10.0)
    # kinetic + internal should now be 11; 11.2 is a drift of 0.2 on 10 released
    assert math.isclose(b.error(3.0, 8.2), 0.02)


def test_a_run_that_starts_with_no_energy_is_measured_against_what_it_holds():
    # problem 3 at rest: E0 = 0 and nothing released yet, while round-off sets particles moving
    b = EnergyBalance.start(0.0, 0.0)
    assert b.error(0.0, 0.0) == 0.0
    err = b.error(4.0e-10, -4.2e-10)
    assert math.isclose(err, -0.2e-10 / 8.2e-10)
    assert abs(err) <= 1.0  # a fraction of the energy present, never 1e+286
