"""Huygens lighting times for programmed burn (``detsph.burn.huygens``, docs/method.md §3) against
exact first-arrival times.

- Shadow: a point detonator in an HE slab with an inert rectangular obstacle.  The exact time
  is the shortest path around the obstacle (straight where the detonator is visible; around one
  or two corners in the shadow: t = (|det - corner| + ... + |corner - x|) / D), by Dijkstra over
  the obstacle corners with an independent visibility test.  Measured max error at
  fmm_refine = 3 (grid g = dx / 3): 0.43 dx / D at dx = 0.4 and 0.2 mm (0.1 mm too), the
  marched time late near the far corner and at most 0.11 dx / D early; mean 0.12 dx / D over
  the shadow; zero where visible.  First order in g: 1.28 g / D at fmm_refine = 1, 3 and 5.
  Bound: dx / D.  The straight-line rule is early by up to 5.2 (dx = 0.4 mm) and 11.4
  (dx = 0.2 mm) dx / D in the shadow.
- Two explosives: a plane wave crossing an interface normal to it, t = x1/D1 + (x - x1)/D2,
  fast into slow and slow into fast (max error 0.006 dx / D2); a point detonator with a slower
  second explosive (Fermat: t = min over the interface point s of |det - s|/D1 + |s - x|/D2;
  max error 0.021 dx / D2).
- Problem 1 (plane detonator, one explosive): identical to the straight-line times.
- Explosive walled in by inert material never lights; inert particles carry +inf.
"""

import dataclasses
import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from detsph.burn import lighting
from detsph.deck import load_deck, problem_from_dict
from detsph.geometry import build_particles
from detsph.solver.tables import MaterialTables

D1 = 7.53  # he-p1


def _deck(regions, dets, dx, refine=3, materials=None, x=20.0, y=10.0):
    mats = {"he": {"from": "he-p1"}, "inert": {"from": "al-paper"},
            "slow": {"from": "he-p1", "burn": {"D": "5 km/s"}},
            "fast": {"from": "he-p1", "burn": {"D": "9 km/s"}}}
    return {"time": {"end": "1 us"}, "resolution": {"dx": f"{dx} mm"},
            "domain": {"x": ["0 mm", f"{x} mm"], "y": ["0 mm", f"{y} mm"]},
            "materials": materials or mats, "regions": regions, "detonators": dets,
            "burn": {"fmm_refine": refine}}


def _rect(name, mat, x, y):
    """A rectangular region x = (x0, x1), y = (y0, y1) mm."""
    return {"name": name, "material": mat, "x": [f"{x[0]} mm", f"{x[1]} mm"],
            "y": [f"{y[0]} mm", f"{y[1]} mm"]}


def _times(prob):
    parts = build_particles(prob)
    speed = MaterialTables.pack(prob.materials).speed[parts.material]
    dom, bnd = prob.domain, prob.boundary
    t = lighting.lighting_times(prob.lighting, parts.x, speed, prob.detonators,
                                spacing=parts.h0 / prob.sph.h_factor, dx=dom.dx,
                                box=(dom.x, dom.y),
                                periodic=(bnd.left == "periodic", bnd.bottom == "periodic"))
    return parts, speed, t


# ----------------------------------------------------------------------------- shadow
OB = (6.0, 8.0, 2.0, 6.0)  # inert obstacle x0, x1, y0, y1 (mm)
DET = (2.0, 4.0)


def _blocked(p, q):
    """Whether the segment p-q passes through the open obstacle (Liang-Barsky clip)."""
    x0, x1, y0, y1 = OB
    d = q - p
    t0, t1 = 0.0, 1.0
    for pk, qk in ((-d[0], p[0] - x0), (d[0], x1 - p[0]), (-d[1], p[1] - y0),
                   (d[1], y1 - p[1])):
        if pk == 0:
            if qk <= 0:
                return False
        elif pk < 0:
            t0 = max(t0, qk / pk)
        else:
            t1 = min(t1, qk / pk)
    if t1 - t0 <= 1e-12:
        return False
    m = p + 0.5 * (t0 + t1) * d
    return x0 < m[0] < x1 and y0 < m[1] < y1


def _exact_around(pts):
    nodes = [np.array(DET)] + [np.array(c) for c in ((OB[0], OB[2]), (OB[1], OB[2]),
                                                     (OB[0], OB[3]), (OB[1], OB[3]))]
    best, done = [0.0] + [math.inf] * 4, [False] * 5
    for _ in range(5):  # Dijkstra over the detonator and the four corners
        k = min((b, i) for i, b in enumerate(best) if not done[i])[1]
        done[k] = True
        for j in range(5):
            if not done[j] and not _blocked(nodes[k], nodes[j]):
                best[j] = min(best[j], best[k] + float(np.linalg.norm(nodes[k] - nodes[j])))
    return np.array([min(best[k] + np.linalg.norm(nodes[k] - x) for k in range(5)
                         if not _blocked(nodes[k], x)) for x in pts])


def _obstacle_deck(dx, refine=3):
    regions = [{"name": "left", "material": "he", "x": ["0 mm", "6 mm"]},
               {"name": "below", "material": "he", "x": ["6 mm", "8 mm"], "y": ["0 mm", "2 mm"]},
               {"name": "obstacle", "material": "inert", "x": ["6 mm", "8 mm"],
                "y": ["2 mm", "6 mm"]},
               {"name": "above", "material": "he", "x": ["6 mm", "8 mm"],
                "y": ["6 mm", "10 mm"]},
               {"name": "right", "material": "he", "x": ["8 mm", "20 mm"]}]
    dets = [{"type": "point", "point": [f"{DET[0]} mm", f"{DET[1]} mm"], "time": "0.1 us"}]
    return problem_from_dict(_deck(regions, dets, dx, refine))


@pytest.mark.parametrize("dx", [0.4, 0.2])
def test_shadow_of_inert_obstacle(dx):
    prob = _obstacle_deck(dx)
    parts, speed, t = _times(prob)
    he = speed > 0
    assert np.all(np.isinf(t[~he]))
    exact = 0.1 + _exact_around(parts.x[he]) / D1
    err = (t[he] - exact) / (dx / D1)
    straight = 0.1 + np.hypot(*(parts.x[he] - DET).T) / D1
    shadow = exact > straight + 1e-12
    assert shadow.sum() > 100 and np.max(exact - straight) > 5 * dx / D1  # a real shadow
    assert np.max(np.abs(err)) < 1.0, np.max(np.abs(err))            # measured 0.43
    assert np.max(np.abs(err[~shadow])) < 1e-9                       # exact where visible
    assert np.mean(np.abs(err[shadow])) < 0.25                        # measured 0.12


def test_shadow_error_is_first_order_in_grid():
    dx = 0.4
    errs = []
    for refine in (1, 3, 5):
        parts, speed, t = _times(_obstacle_deck(dx, refine))
        he = speed > 0
        exact = 0.1 + _exact_around(parts.x[he]) / D1
        errs.append(np.max(np.abs(t[he] - exact)) * D1 / (dx / refine))  # in g / D
    # max error about 1.3 g / D at every refinement (first order), falling with g
    assert all(0.5 < e < 2.0 for e in errs), errs


# ----------------------------------------------------------------------------- two explosives
@pytest.mark.parametrize("second", ["slow", "fast"])
def test_plane_wave_across_two_explosives(second):
    x1, dx = 7.0, 0.2
    regions = [{"material": "he", "x": ["0 mm", f"{x1} mm"]},
               {"material": second, "x": [f"{x1} mm", "20 mm"]}]
    dets = [{"type": "plane", "point": ["0 mm", "0 mm"], "normal": [1.0, 0.0]}]
    prob = problem_from_dict(_deck(regions, dets, dx, y=2.0))
    parts, speed, t = _times(prob)
    d2 = prob.materials[second].burn.D
    x = parts.x[:, 0]
    exact = np.where(x < x1, x / D1, x1 / D1 + (x - x1) / d2)
    err = np.abs(t - exact)
    # the straight-line rule uses the particle's own D over the whole path: wrong by
    # x1 |1/D1 - 1/D2| in the second explosive
    straight = lighting.straight_times(parts.x, speed, prob.detonators)
    assert np.max(np.abs(straight - exact)) > 0.9 * x1 * abs(1 / D1 - 1 / d2)
    # measured: 0 in the first explosive; in the second 2.5e-4 us (slow) and 8.0e-5 us (fast),
    # about 0.006 dx / D2; bound: (g/2)|1/D1 - 1/D2| (2.2e-3 and 7.2e-4 us), the half grid
    # cell next to the interface marched at the wrong D
    assert np.max(err[x < x1]) < 1e-12
    assert np.max(err) <= 0.5 * (dx / 3) * abs(1 / D1 - 1 / d2) + 1e-9, np.max(err)


def test_point_detonator_refracted_into_slower_explosive():
    x1, dx, det = 5.0, 0.2, (2.0, 1.0)
    regions = [{"material": "he", "x": ["0 mm", f"{x1} mm"]},
               {"material": "slow", "x": [f"{x1} mm", "20 mm"]}]
    dets = [{"type": "point", "point": [f"{det[0]} mm", f"{det[1]} mm"]}]
    prob = problem_from_dict(_deck(regions, dets, dx))
    parts, _, t = _times(prob)
    d2 = 5.0
    exact = np.empty(parts.n)
    for k, (px, py) in enumerate(parts.x):
        if px < x1:  # no head wave: the second explosive is slower
            exact[k] = math.hypot(px - det[0], py - det[1]) / D1
        else:  # Fermat: cross the interface at (x1, s)
            def f(s, px=px, py=py):
                return math.hypot(x1 - det[0], s - det[1]) / D1 + math.hypot(px - x1,
                                                                            py - s) / d2

            exact[k] = minimize_scalar(f, bounds=(min(det[1], py), max(det[1], py)),
                                       method="bounded", options={"xatol": 1e-10}).fun \
                if py != det[1] else f(det[1])
    err = np.abs(t - exact) / (dx / d2)
    assert np.max(err) < 0.1, np.max(err)   # measured 0.021 dx / D2
    assert np.max(err[parts.x[:, 0] < x1]) < 1e-9


# ----------------------------------------------------------------------------- other cases
def test_p1_huygens_equals_straight_line():
    prob = load_deck("p1", ["resolution.n=300"])
    assert prob.lighting.method == "huygens"
    parts, speed, t = _times(prob)
    assert np.array_equal(t, lighting.straight_times(parts.x, speed, prob.detonators))
    assert np.allclose(t, parts.x[:, 0] / 7.53, rtol=1e-14)


def test_walled_in_explosive_never_lights_and_detonators_combine():
    regions = [_rect("pocket", "he", (9, 11), (4, 6)),
               _rect("wall_s", "inert", (8, 12), (3, 4)),
               _rect("wall_n", "inert", (8, 12), (6, 7)),
               _rect("wall_w", "inert", (8, 9), (4, 6)),
               _rect("wall_e", "inert", (11, 12), (4, 6)),
               _rect("left", "he", (0, 8), (0, 10)), _rect("right", "he", (12, 20), (0, 10)),
               _rect("below", "he", (8, 12), (0, 3)), _rect("above", "he", (8, 12), (7, 10))]
    dets = [{"type": "point", "point": ["1 mm", "1 mm"], "time": "0 us"},
            {"type": "line", "point": ["19 mm", "1 mm"], "end": ["19 mm", "9 mm"],
             "time": "0.5 us"}]
    prob = problem_from_dict(_deck(regions, dets, 0.2))
    parts, speed, t = _times(prob)
    pocket = (np.abs(parts.x[:, 0] - 10) < 1) & (np.abs(parts.x[:, 1] - 5) < 1)
    assert pocket.sum() == 100 and np.all(speed[pocket] > 0) and np.all(np.isinf(t[pocket]))
    assert np.all(np.isinf(t[speed == 0]))
    assert np.all(np.isfinite(t[(speed > 0) & ~pocket]))
    # both detonators in sight of the far left and far right columns
    edge = (parts.x[:, 0] < 6) | (parts.x[:, 0] > 14)
    d_point = np.hypot(parts.x[:, 0] - 1, parts.x[:, 1] - 1) / D1
    d_line = 0.5 + np.hypot(np.maximum(0, np.abs(parts.x[:, 0] - 19)),
                            np.maximum(0, np.maximum(1 - parts.x[:, 1], parts.x[:, 1] - 9))
                            ) / D1
    assert np.allclose(t[edge], np.minimum(d_point, d_line)[edge], rtol=0, atol=1e-12)


def test_window_gives_the_whole_grid_times(monkeypatch):
    """The march runs on the explosive's window of the grid (``explosive_window``): every
    node outside it is masked, so the times are those of the march over the whole domain,
    to the bit.  A small booster with an inert post (a shadow) and a slower explosive beside
    it, in a large inert domain; a point detonator on the booster's edge and a line detonator
    across the slower explosive."""
    from detsph.burn import huygens

    regions = [_rect("b_left", "he", (3, 5), (2, 7)), _rect("b_right", "he", (6, 9), (2, 7)),
               _rect("b_below", "he", (5, 6), (2, 3)), _rect("b_above", "he", (5, 6), (5, 7)),
               _rect("post", "inert", (5, 6), (3, 5)), _rect("slow", "slow", (9, 11), (2, 7)),
               _rect("west", "inert", (0, 3), (0, 10)),
               _rect("east", "inert", (11, 20), (0, 10)),
               _rect("south", "inert", (3, 11), (0, 2)),
               _rect("north", "inert", (3, 11), (7, 10))]
    dets = [{"type": "point", "point": ["3 mm", "4 mm"], "time": "0 us"},
            {"type": "line", "point": ["10 mm", "2 mm"], "end": ["10 mm", "7 mm"],
             "time": "0.4 us"}]
    prob = problem_from_dict(_deck(regions, dets, 0.2))
    parts, speed, t = _times(prob)
    (s0, s1), (w0, w1) = huygens.explosive_window(
        parts.x[speed > 0], np.full(int((speed > 0).sum()), 0.2), (0.0, 0.0), 0.2 / 3,
        (300, 150), (False, False))
    assert w0 * w1 < 0.3 * 300 * 150  # the window is a small part of the grid
    whole = huygens.explosive_window  # the whole grid instead: the same times, bit for bit
    monkeypatch.setattr(huygens, "explosive_window",
                        lambda xh, sp, o, g, shape, per: ((0, 0), tuple(shape)))
    _, _, t_whole = _times(prob)
    assert whole is not huygens.explosive_window
    lit = np.isfinite(t)
    assert lit.sum() > 0.9 * (speed > 0).sum()
    assert np.array_equal(t.view(np.uint64), t_whole.view(np.uint64))


def test_t_light_is_a_snapshot_field(tmp_path):
    from detsph import Simulation, read_run

    regions = [
        {"name": "he_l", "material": "he", "x": ["0 mm", "4 mm"]},
        {"name": "he_r", "material": "he", "x": ["6 mm", "10 mm"]},
        {"name": "he_s", "material": "he", "shape": "polygon",
         "vertices": [["4 mm", "0 mm"], ["6 mm", "0 mm"], ["6 mm", "2 mm"], ["4 mm", "2 mm"]]},
        {"name": "block", "material": "inert", "shape": "polygon",
         "vertices": [["4 mm", "2 mm"], ["6 mm", "2 mm"], ["6 mm", "4 mm"], ["4 mm", "4 mm"]]},
    ]
    deck = _deck(regions, [{"type": "point", "point": ["0 mm", "3 mm"]}], 0.5, x=10.0, y=4.0)
    deck["time"] = {"end": "0.3 us"}
    deck["output"] = {"times": ["0.15 us"]}
    sim = Simulation(problem_from_dict(deck))
    by_id = np.empty(sim.particles.n)
    by_id[sim.particles.id] = sim.particles.t_light
    sim.run(tmp_path, progress=False)
    snap = read_run(tmp_path)[-1]
    assert np.array_equal(snap.t_light, by_id[snap.id])
    assert np.array_equal(snap["t_light"], snap.t_light)
    inert = snap.material == snap.material_names.index("inert")
    assert np.all(np.isinf(snap.t_light[inert])) and np.all(np.isfinite(snap.t_light[~inert]))
    # the block shadows the far side: later than the straight line there
    x0 = read_run(tmp_path)[0].x
    behind = (~inert) & (x0[:, 0] > 6) & (x0[:, 1] > 2.5)
    straight = np.hypot(x0[:, 0], x0[:, 1] - 3) / D1
    assert np.all(snap.t_light[behind] > straight[behind] + 1e-3)
    # lit exactly the particles whose time has come
    assert np.array_equal(snap.W[~inert] == 0.0, snap.t_light[~inert] <= snap.t + 1e-12)
    assert 'Name="t_light"' in (tmp_path / "snapshots.xdmf").read_text()


def test_lighting_deck_option():
    from detsph import DeckError

    prob = load_deck("p1", ["resolution.n=300", "burn.lighting='straight'"])
    assert prob.lighting.method == "straight"
    with pytest.raises(DeckError, match=r"\[burn.lighting\].*did you mean 'huygens'"):
        load_deck("p1", ["burn.lighting='hygens'"])
    with pytest.raises(DeckError, match=r"\[burn.fmm_refine\] = 2: must be odd"):
        load_deck("p1", ["burn.fmm_refine=2"])
    # "straight" ignores the obstacle: it equals the straight-line rule everywhere
    d = _obstacle_deck(0.4)
    d = dataclasses.replace(d, lighting=type(d.lighting)(method="straight"))
    parts, speed, t = _times(d)
    he = speed > 0
    assert np.allclose(t[he], 0.1 + np.hypot(*(parts.x[he] - DET).T) / D1, rtol=0, atol=1e-12)
