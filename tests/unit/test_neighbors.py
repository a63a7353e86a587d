"""The cell-linked Verlet list against an O(N^2) search, with ghost images (periodic, walls)."""

import numpy as np
import pytest

from detsph import neighbors
from detsph.boundaries import GhostMap
from detsph.problem import Boundaries, Domain


def _images_brute(x, h, skin, L):
    """Reference: neighbours of each particle over all 9 periodic images, as (j, shift) pairs."""
    out = []
    n = len(x)
    for i in range(n):
        s = set()
        for sx in (-1, 0, 1):
            for sy in (-1, 0, 1):
                d = x[i] - (x + np.array([sx * L[0], sy * L[1]]))
                r = np.hypot(d[:, 0], d[:, 1])
                rc = 2 * np.maximum(h[i], h) + skin
                for j in np.nonzero(r < rc)[0]:
                    if not (j == i and sx == 0 and sy == 0):
                        s.add((int(j), sx, sy))
        out.append(s)
    return out


@pytest.mark.parametrize("variable", [False, True])
def test_random_particles_match_brute_force(variable):
    rng = np.random.default_rng(7)
    n = 600
    x = rng.random((n, 2)) * np.array([2.0, 1.0])
    h = np.full(n, 0.05) if not variable else 0.03 + 0.04 * rng.random(n)
    offsets, nbr = neighbors.build(x, h, n, 0.01)
    ref = neighbors.brute_force(x, h, n, 0.01)
    for i in range(n):
        got = nbr[offsets[i]:offsets[i + 1]]
        assert len(got) == len(set(got.tolist()))
        assert set(got.tolist()) == ref[i]


def test_periodic_images_complete():
    """With periodic x and y, list + ghost map give exactly the minimum-image neighbours."""
    rng = np.random.default_rng(3)
    n = 400
    L = (1.0, 0.6)
    x = rng.random((n, 2)) * np.array(L)
    h = np.full(n, 0.04)
    skin = 0.012
    gm = GhostMap(Domain(x=(0.0, L[0]), y=(0.0, L[1]), dx=0.02),
                  Boundaries(left="periodic", right="periodic", bottom="periodic",
                             top="periodic"))
    src, sign, off = gm.generate(x, 2 * 0.04 + skin)
    xa = np.concatenate([x, sign * x[src] + off])
    ha = np.concatenate([h, h[src]])
    offsets, nbr = neighbors.build(xa, ha, n, skin)
    ref = _images_brute(x, h, skin, L)
    for i in range(n):
        got = set()
        for j in nbr[offsets[i]:offsets[i + 1]]:
            if j < n:
                got.add((int(j), 0, 0))
            else:
                k = j - n
                shift = np.rint(off[k] / np.array(L)).astype(int)
                got.add((int(src[k]), int(shift[0]), int(shift[1])))
        assert got == ref[i]


def test_wall_ghosts_are_mirror_images():
    rng = np.random.default_rng(5)
    x = rng.random((300, 2))
    gm = GhostMap(Domain(x=(0.0, 1.0), y=(0.0, 1.0), dx=0.02),
                  Boundaries(left="wall", right="free", bottom="symmetry", top="free"))
    src, sign, off = gm.generate(x, 0.1)
    g = sign * x[src] + off
    left = (x[:, 0] < 0.1).sum()
    bottom = (x[:, 1] < 0.1).sum()
    corner = ((x[:, 0] < 0.1) & (x[:, 1] < 0.1)).sum()
    assert len(src) == left + bottom + corner
    assert np.all((g[:, 0] < 0) | (g[:, 1] < 0))
    # each ghost is the reflection of its source across x = 0 and/or y = 0
    assert np.allclose(np.abs(g), x[src])


def test_rebuild_criterion_is_conservative():
    """After moves below the skin criterion no pair within 2h is missing from the old list."""
    rng = np.random.default_rng(11)
    n = 500
    x0 = rng.random((n, 2))
    h = np.full(n, 0.03)
    skin = 0.02
    offsets, nbr = neighbors.build(x0, h, n, skin)
    x = x0 + rng.normal(scale=1.0, size=(n, 2)) * 0.004
    x = np.where(np.linalg.norm(x - x0, axis=1)[:, None] < 0.0099, x, x0)
    assert not neighbors.needs_rebuild(x, x0, h, h, skin)
    ref = neighbors.brute_force(x, h, n, 0.0)
    for i in range(n):
        assert ref[i] <= set(nbr[offsets[i]:offsets[i + 1]].tolist())


@pytest.mark.parametrize("variable", [False, True])
def test_half_list_single_pass_matches_two_pass(variable):
    """build_half (one pass into rows, cells behind skipped when sorted) lists exactly the
    pairs of the two-pass search restricted to j > i, in the same order once sorted."""
    rng = np.random.default_rng(13)
    n = 900
    x = rng.random((n, 2))
    h = np.full(n, 0.03) if not variable else 0.02 + 0.03 * rng.random(n)
    skin = 0.01
    gm = GhostMap(Domain(x=(0.0, 1.0), y=(0.0, 1.0), dx=0.02),
                  Boundaries(left="wall", right="free", bottom="symmetry", top="periodic"))

    def with_ghosts(x):
        src, sign, off = gm.generate(x, 2 * h.max() + skin)
        return np.concatenate([x, sign * x[src] + off]), np.concatenate([h, h[src]])

    xa, ha = with_ghosts(x)
    g = neighbors.grid(xa, ha, skin)
    ref_o, ref_n = neighbors.build(xa, ha, n, skin, half=True)
    whole = neighbors.build_half(xa, ha, n, skin, g, ordered=False)
    # cap 2: every block overflows and is scanned again; blocks of 7 and 128 particles, and a
    # buffer of 1 entry that has to grow, give the same list as one block
    for cap, block, hint in ((2, neighbors.BLOCK, 0), (64, 7, 1), (3, 128, 5)):
        o, nb, width = neighbors.build_half(xa, ha, n, skin, g, ordered=False, cap=cap,
                                            size_hint=hint, block=block)
        assert width == np.diff(ref_o).max()
        assert np.array_equal(o, whole[0]) and np.array_equal(nb, whole[1])
        for i in range(n):
            assert set(nb[o[i]:o[i + 1]].tolist()) == set(ref_n[ref_o[i]:ref_o[i + 1]].tolist())
    # sorted by cell of the same grid: the cells behind are skipped, the list is the same
    order, bins = neighbors.sort_by_cell(x, g)
    cx = np.clip(((x[:, 0] - g.lo_x) / g.cell).astype(int), 0, g.ncx - 1)
    cy = np.clip(((x[:, 1] - g.lo_y) / g.cell).astype(int), 0, g.ncy - 1)
    assert np.array_equal(order, np.argsort(cx * g.ncy + cy, kind="stable"))
    x, h = x[order], h[order]
    # the bins sort_by_cell hands on are those of the sorted positions
    again = neighbors.bin_particles(x, g.lo_x, g.lo_y, g.cell, g.ncx, g.ncy)
    assert all(np.array_equal(u, v) for u, v in zip(bins, again, strict=True))
    xa, ha = with_ghosts(x)
    assert neighbors.grid(xa, ha, skin) == g
    o1, n1, _ = neighbors.build_half(xa, ha, n, skin, g, ordered=True)
    o2, n2, _ = neighbors.build_half(xa, ha, n, skin, g, ordered=False)
    o3, n3, _ = neighbors.build_half(xa, ha, n, skin, g, ordered=True, bins=bins)
    assert np.array_equal(o1, o2) and np.array_equal(n1, n2)
    assert np.array_equal(o1, o3) and np.array_equal(n1, n3)
    ref_o, ref_n = neighbors.build(xa, ha, n, skin, half=True)
    for i in range(n):
        assert set(n1[o1[i]:o1[i + 1]].tolist()) == set(ref_n[ref_o[i]:ref_o[i + 1]].tolist())
    # the largest real neighbour of each row, read while the rows are compacted (blocks of
    # 7, so across block edges), is that of the finished list, and gives the same strips
    far = np.full(n, -7, np.int64)
    o4, n4, _ = neighbors.build_half(xa, ha, n, skin, g, ordered=True, bins=bins, far=far,
                                     block=7)
    reals = [[j for j in n4[o4[i]:o4[i + 1]].tolist() if j < n] for i in range(n)]
    assert np.array_equal(far, [max(r + [i]) for i, r in enumerate(reals)])
    assert any(far[i] > i for i in range(n)) and any(far[i] == i for i in range(n))
    assert np.array_equal(neighbors.strips(o4, n4, n, far), neighbors.strips(o4, n4, n))


def test_permute_reorders_every_field():
    """``Particles.permute`` (the reordering of a rebuild, gathered in parallel) gives each
    field exactly NumPy's ``a[order]``; a mask keeps the particles it marks; an index outside
    the set is refused."""
    from detsph.particles import FIELDS, Particles

    rng = np.random.default_rng(5)
    n = 1000
    p = Particles.empty(n)
    for f in FIELDS:
        a = getattr(p, f.name)
        a[...] = rng.integers(-50, 50, a.shape) if a.dtype.kind == "i" else rng.random(a.shape)
    ref = {f.name: getattr(p, f.name).copy() for f in FIELDS}
    order = rng.permutation(n)
    p.permute(order)
    for f in FIELDS:
        got = getattr(p, f.name)
        assert got.dtype == ref[f.name].dtype and got.flags.c_contiguous
        assert np.array_equal(got, ref[f.name][order])
    keep = rng.random(n) < 0.3
    p.permute(keep)
    for f in FIELDS:
        assert np.array_equal(getattr(p, f.name), ref[f.name][order][keep])
    with pytest.raises(IndexError):
        p.permute(np.array([0, p.n]))
