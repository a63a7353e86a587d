"""Run-distance extraction (``analysis.popplot``) against trajectories with a known answer."""

import numpy as np

from detsph.analysis.popplot import power_fit, run_distance


def test_two_line_construction_on_a_known_trajectory():
    """Front at 4 km/s accelerating smoothly to 7.58 km/s: the extrapolated lines meet at
    the exact intersection of the two asymptotes."""
    t = np.arange(0.0, 6.0, 0.1)
    d, u, ts = 7.58, 4.0, 2.0
    w = 0.3  # width of the transition (us): a hyperbola between the two asymptotes

    def bend(tt):
        return 0.5 * ((tt - ts) + np.sqrt((tt - ts) ** 2 + w ** 2))

    x = 15.0 + u * t + (d - u) * (bend(t) - bend(0.0))
    rd = run_distance(t, x, 15.0, d)
    # asymptotes x - 15 = u t - (d - u) bend(0) and that + (d - u)(t - ts) meet at t = ts
    assert abs(rd.tstar - ts) < 0.05
    assert abs(rd.xstar - (u * ts - (d - u) * bend(0.0))) < 0.15
    assert abs(rd.u_shock - u) < 0.05 and abs(rd.d_final - d) < 0.05
    assert rd.t_speed > ts  # the speed criterion fires later, inside the transition


def test_fast_transition_does_not_bend_the_initial_shock_line():
    """A transition at 0.35 us (an HMX-like high-pressure point), sampled every 0.02 us: the
    initial-shock line must come from before the transition, not from a fixed 0.4 us window
    that contains it (which gave x* 7 % long here)."""
    t = np.arange(0.0, 2.0, 0.02)
    d, u, ts = 8.82, 4.7, 0.35
    x = 15.0 + np.where(t < ts, u * t, u * ts + d * (t - ts))
    rd = run_distance(t, x, 15.0, d)
    assert abs(rd.tstar - ts) < 0.02 and abs(rd.xstar - u * ts) < 0.05
    assert abs(rd.u_shock - u) < 1e-6


def test_overdriven_detonation_gives_x_star_independent_of_the_sample_length():
    """A new detonation overdriven to 1.15 D_CJ and relaxing to D_CJ with a 1 us time
    constant: x* must not depend on how long the sample runs after the transition (a line
    through all of an 8 us sample meets the initial-shock line late); the answer is the
    intersection of the initial shock with the detonation's first microsecond."""
    d, u, ts, tau = 7.58, 4.5, 0.5, 1.0
    t = np.arange(0.0, 8.0, 0.02)
    s = np.maximum(t - ts, 0.0)
    x = 15.0 + np.where(t < ts, u * t, u * ts + d * s + 0.15 * d * tau * (1 - np.exp(-s / tau)))
    short = t <= ts + 1.5
    a = run_distance(t[short], x[short], 15.0, d)
    b = run_distance(t, x, 15.0, d)
    assert abs(a.xstar - b.xstar) < 1e-9
    # the detonation's first microsecond, fitted by a line, meets u t slightly before ts
    ss = s[(t >= ts) & (t <= ts + 1.0)]
    slope = np.polyfit(ss, d * ss + 0.15 * d * tau * (1 - np.exp(-ss / tau)), 1)
    t_meet = ts - slope[1] / (slope[0] - u)
    assert abs(a.tstar - t_meet) < 0.03 and abs(a.xstar - u * t_meet) < 0.1


def test_no_detonation_gives_nan():
    t = np.arange(0.0, 5.0, 0.1)
    rd = run_distance(t, 15.0 + 4.0 * t, 15.0, 7.58)
    assert np.isnan(rd.xstar) and abs(rd.u_shock - 4.0) < 1e-9


def test_power_fit_recovers_the_pop_plot():
    a, b = 1.11, 0.65
    p = np.array([3.0, 5.0, 8.0, 12.0])
    x = 10 ** ((a - np.log10(p)) / b)
    fa, fb = power_fit(p, x)
    assert abs(fa - a) < 1e-12 and abs(fb - b) < 1e-12
