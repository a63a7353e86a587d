"""Region shapes on the particle lattice (``detsph.geometry``; docs/method.md §7 layouts).

- Area: particle count times dx^2 against the exact area of the shape.  The error comes from
  the lattice cells cut by the boundary; it averages out along the boundary, and at dx = 0.4 mm
  for shapes about 20 mm across it is below 0.2 % (measured: triangle +0.18 %, ten-point star
  -0.08 %, disc -0.07 %, annulus sector -0.19 %).  Tolerance 0.5 %.
- Partition: a disc cut into an inner disc and two half-annulus sectors, centred on a lattice
  point so that many points lie exactly on the cuts (the rays at 0 and 180 deg and the circle
  between the pieces), holds every lattice point of the whole disc exactly once; likewise a
  square cut along its diagonal into two triangles.
- Deck errors at load time, naming the key path and the rule.
"""

import math

import numpy as np
import pytest

from detsph import DeckError, load_deck
from detsph.deck import problem_from_dict
from detsph.geometry import build_particles, lattice, region_lattice, shape_area


def _deck(regions, dx="0.4 mm"):
    return {"time": {"end": "1 us"}, "resolution": {"dx": dx},
            "domain": {"x": ["-20 mm", "20 mm"], "y": ["-20 mm", "20 mm"]},
            "materials": {"gas": {"from": "ideal-gas-1.4"}}, "regions": regions}


def _mm(v):
    return f"{v!r} mm"


STAR = [[_mm(round(9 * (1 if k % 2 == 0 else 0.45) * math.cos(math.pi * k / 5 + 0.1), 6)),
         _mm(round(9 * (1 if k % 2 == 0 else 0.45) * math.sin(math.pi * k / 5 + 0.1), 6))]
        for k in range(10)]

SHAPES = {
    "triangle": {"shape": "polygon",
                 "vertices": [["-10 mm", "-10 mm"], ["10 mm", "-5 mm"], ["3 mm", "12 mm"]]},
    "star": {"shape": "polygon", "vertices": STAR},
    "disc": {"shape": "disc", "centre": ["0.13 mm", "-0.31 mm"], "r_outer": "9.3 mm"},
    "sector": {"shape": "annulus", "centre": ["1.1 mm", "0.7 mm"], "r_inner": "3.3 mm",
               "r_outer": "11 mm", "angles": ["-50 deg", "115 deg"]},
}


@pytest.mark.parametrize("name", list(SHAPES))
def test_particle_area_matches_shape_area(name):
    prob = problem_from_dict(_deck([dict(material="gas", **SHAPES[name])]))
    reg, dx = prob.regions[0], prob.domain.dx
    parts = build_particles(prob)
    exact = shape_area(reg)
    if name == "star":  # shoelace area, computed independently of geometry.shape_area
        v = np.array([[float(a.split()[0]), float(b.split()[0])] for a, b in STAR])
        assert exact == pytest.approx(0.5 * abs(np.sum(v[:, 0] * np.roll(v[:, 1], -1)
                                                       - np.roll(v[:, 0], -1) * v[:, 1])))
    if name == "sector":
        assert exact == pytest.approx(math.pi * (11 ** 2 - 3.3 ** 2) * 165 / 360)
    assert abs(parts.n * dx * dx - exact) / exact < 0.005, (parts.n * dx * dx, exact)
    assert np.allclose(parts.mass, prob.materials["gas"].rho0 * dx * dx)


def _keys(pts, x0, dx):
    return set(map(tuple, np.rint((pts - x0) / dx - 0.5).astype(np.int64).tolist()))


def test_disc_split_into_sectors_claims_each_point_once():
    c = ["0.2 mm", "0.2 mm"]  # a lattice point (domain origin -20 mm, dx 0.4 mm)
    pieces = [
        {"name": "core", "shape": "disc", "centre": c, "r_outer": "4 mm"},
        {"name": "upper", "shape": "annulus", "centre": c, "r_inner": "4 mm",
         "r_outer": "8 mm", "angles": ["0 deg", "180 deg"]},
        {"name": "lower", "shape": "annulus", "centre": c, "r_inner": "4 mm",
         "r_outer": "8 mm", "angles": ["180 deg", "360 deg"]},
    ]
    prob = problem_from_dict(_deck([dict(material="gas", **p) for p in pieces]))
    parts = build_particles(prob)
    got = np.rint((parts.x + 20.0) / 0.4 - 0.5).astype(np.int64)
    assert len(np.unique(got, axis=0)) == parts.n  # no lattice point twice
    whole = problem_from_dict(_deck([{"material": "gas", "shape": "disc", "centre": c,
                                      "r_outer": "8 mm"}])).regions[0]
    ref = lattice(whole, -20.0, -20.0, 0.4)
    assert _keys(parts.x, -20.0, 0.4) == _keys(ref, -20.0, 0.4)
    # the cuts pass through lattice points: on the rays and on the 4 mm circle
    rel = parts.x - 0.2
    r = np.hypot(rel[:, 0], rel[:, 1])
    assert np.sum(np.isclose(rel[:, 1], 0.0) & (r > 4 - 1e-9)) == 20
    assert np.sum(np.isclose(r, 4.0)) >= 4
    # and every point of the whole disc by a direct test (independent of geometry.contains)
    i, j = np.meshgrid(np.arange(100), np.arange(100), indexing="ij")
    px, py = -20 + (i + 0.5) * 0.4, -20 + (j + 0.5) * 0.4
    assert parts.n == int(np.sum((px - 0.2) ** 2 + (py - 0.2) ** 2 < 64.0 - 1e-9))


def test_square_split_along_diagonal():
    a, b = ["-4.2 mm", "-4.2 mm"], ["4.6 mm", "4.6 mm"]  # corners on lattice points
    tri1 = {"shape": "polygon", "vertices": [a, ["4.6 mm", "-4.2 mm"], b]}
    tri2 = {"shape": "polygon", "vertices": [a, b, ["-4.2 mm", "4.6 mm"]]}
    prob = problem_from_dict(_deck([dict(material="gas", **t) for t in (tri1, tri2)]))
    parts = build_particles(prob)
    sq = problem_from_dict(_deck([{"material": "gas", "x": ["-4.2 mm", "4.6 mm"],
                                   "y": ["-4.2 mm", "4.6 mm"]}])).regions[0]
    ref, dx = region_lattice(sq, -20.0, -20.0, 0.4)
    assert parts.n == len(ref) == 22 * 22
    assert _keys(parts.x, -20.0, 0.4) == _keys(ref, -20.0, 0.4)


def test_overlap_is_a_deck_error_naming_both():
    regs = [{"name": "plate", "material": "gas", "x": ["-10 mm", "0 mm"]},
            {"name": "pellet", "material": "gas", "shape": "disc", "centre": ["1 mm", "0 mm"],
             "r_outer": "2 mm"}]
    with pytest.raises(DeckError, match=r"\[regions.1\] region 'pellet' \(regions.1\) overlaps "
                       r"region 'plate' \(regions.0\): both claim \d+ lattice"):
        problem_from_dict(_deck(regs))
    regs[1]["centre"] = ["2.01 mm", "0 mm"]  # now only touching: no common lattice point
    assert problem_from_dict(_deck(regs))


BAD = [
    ({"shape": "polygon", "vertices": [["0 mm", "0 mm"], ["1 mm", "0 mm"]]},
     r"\[regions.0.vertices\] 2 vertices: a polygon needs at least 3"),
    ({"shape": "polygon", "vertices": [["0 mm", "0 mm"], ["4 mm", "4 mm"], ["4 mm", "0 mm"],
                                       ["0 mm", "4 mm"]]},
     r"\[regions.0.vertices\] edges 0-1 and 2-3 intersect \(the polygon is not simple\)"),
    ({"shape": "polygon", "vertices": [["0 mm", "0 mm"], ["4 mm", "0"], ["0 mm", "4 mm"]]},
     r"\[regions.0.vertices\] vertex 1: item 1: '0' is not"),
    ({"shape": "annulus", "centre": ["0 mm", "0 mm"], "r_inner": "5 mm", "r_outer": "5 mm"},
     r"\[regions.0.r_inner\] r_inner = 5 mm >= r_outer = 5 mm"),
    ({"shape": "disc", "centre": ["0 mm", "0 mm"], "r_outer": "5 mm",
      "angles": ["90 deg", "10 deg"]}, r"\[regions.0.angles\].*a0 < a1 <= a0 \+ 360"),
    ({"shape": "disc", "centre": ["0 mm", "0 mm"], "r_outer": "0.1 mm"},
     r"\[regions.0\] region 'region0' holds no particle"),
    ({"shape": "disc", "centre": ["0 mm", "0 mm"], "r_outer": "5 mm", "x": ["0 mm", "1 mm"]},
     r"\[regions.0.x\] 'x' does not apply to shape = \"disc\""),
    ({"shape": "disc", "centre": ["18 mm", "0 mm"], "r_outer": "5 mm"},
     r"extends outside the domain"),
]


@pytest.mark.parametrize(("region", "pattern"), BAD)
def test_bad_shapes_are_deck_errors(region, pattern):
    with pytest.raises(DeckError, match=pattern):
        problem_from_dict(_deck([dict(material="gas", **region)]))


def test_shape_error_names_file_and_line(tmp_path):
    deck = tmp_path / "d.toml"
    deck.write_text("""[time]
end = "1 us"
[resolution]
dx = "0.5 mm"
[domain]
x = ["0 mm", "10 mm"]
y = ["0 mm", "10 mm"]
[materials.gas]
from = "ideal-gas-1.4"
[[regions]]
material = "gas"
x = ["0 mm", "5 mm"]
[[regions]]
material = "gas"
shape = "polygon"
vertices = [["5 mm", "0 mm"], ["9 mm", "0 mm"]]
""")
    with pytest.raises(DeckError, match=rf"{deck}:16: \[regions.1.vertices\]"):
        load_deck(deck)


def test_point_detonator_must_touch_an_explosive_shape():
    deck = _deck([{"material": "he", "shape": "disc", "centre": ["0 mm", "0 mm"],
                   "r_outer": "10 mm"}])
    deck["materials"] = {"he": {"from": "he-p1"}}
    deck["detonators"] = [{"type": "point", "point": ["9.9 mm", "0 mm"]}]
    assert problem_from_dict(deck).detonators[0].point == (9.9, 0.0)
    # inside the disc's bounding box but 1.7 mm from the disc
    deck["detonators"] = [{"type": "point", "point": ["8.5 mm", "8.5 mm"]}]
    with pytest.raises(DeckError, match=r"\[detonators.0.point\].*not in or on an explosive"):
        problem_from_dict(deck)
