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


def _bent_front(t, d=7.58, u=4.2, ts=0.35, w=0.05):
    """A front at u bending into d over about w around ts (a hyperbola between the two
    asymptotes x - 15 = u t and x - 15 = u ts + d (t - ts))."""
    return 15.0 + u * t + (d - u) * 0.5 * ((t - ts) + np.sqrt((t - ts) ** 2 + w * w)) \
        - (d - u) * 0.5 * (-ts + np.sqrt(ts * ts + w * w))


def test_x_star_does_not_depend_on_the_sampling():
    """One fast transition (t* = 0.35 us, as at U = 1.35 km/s in problem 2) read at every step
    of a run (0.0007 us, slightly uneven like an SPH step) and every 0.005, 0.01 and 0.02 us:
    the speeds are fitted over a fixed time (SPEED_SPAN) and the detonation must persist for a
    fixed time (PERSIST_SPAN), so the four samplings give x* within 1 % of each other and of
    the asymptotes' intersection (measured: 1.4884-1.4889 mm against 1.4640 mm; the 1.7 % is
    the bend's own width, w = 0.05 us, which the two-line construction straddles)."""
    rng = np.random.default_rng(3)
    t_step = np.cumsum(np.full(2400, 0.0007) * (1 + 0.2 * rng.random(2400)))
    d, u, ts = 7.58, 4.2, 0.35
    got = []
    for t in (t_step, np.arange(0.0, 1.6, 0.005), np.arange(0.0, 1.6, 0.01),
              np.arange(0.0, 1.6, 0.02)):
        t = t[t < 1.6]
        got.append(run_distance(t, _bent_front(t), 15.0, d).xstar)
    exact = u * ts - (d - u) * 0.5 * (-ts + np.sqrt(ts * ts + 0.05 ** 2))
    assert max(got) / min(got) - 1 < 0.01, got
    assert all(abs(g / exact - 1) < 0.02 for g in got), (got, exact)


def test_local_speed_fits_over_a_fixed_time():
    """On x = 3 t^2 the slope of a centred fit over +-SPEED_SPAN is 6 t exactly (a parabola's
    chord slope is its mid-point derivative), whatever the spacing; at coarse spacing the
    fit widens to two samples either side (the old five-point fit)."""
    from detsph.analysis.popplot import SPEED_SPAN, local_speed

    for dt in (0.001, 0.005, 0.02):
        t = np.arange(0.0, 1.0, dt)
        v = local_speed(t, 3 * t * t)
        inner = (t > SPEED_SPAN + dt) & (t < t[-1] - SPEED_SPAN - dt)
        assert np.allclose(v[inner], 6 * t[inner], atol=1e-9)
    t = np.arange(0.0, 2.0, 0.1)  # five-point fits
    v = local_speed(t, 3 * t * t)
    assert np.allclose(v[2:-2], 6 * t[2:-2], atol=1e-9)


def test_front_position_is_interpolated_between_bins():
    """A linear pressure ramp p = 10 (20 - x) over a lattice of dx = 0.1 mm: the 1 GPa crossing
    is at 19.9 mm exactly, not at a bin centre."""
    from detsph.analysis.popplot import front_position

    x = np.repeat(np.arange(15.05, 25.0, 0.1), 4)
    p = np.clip(10.0 * (20.0 - x), 0.0, None)
    assert abs(front_position(x, p, 0.1) - 19.9) < 1e-9
