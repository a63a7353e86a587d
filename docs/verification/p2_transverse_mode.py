"""Problem 2's strip: the growth of the transverse velocity in the shocked explosive
(docs/verification/p2_sph_vs_grid.md §11).

Runs problem 2 as ``detsph.workflows.verify.p2_xstar`` builds it (screen velocity U, n
particles along the 60 mm strip, four rows between two rigid walls), with snapshots every
0.25 us, for a set of variants, and prints and plots, against time, the largest |v_y| of the
explosive: in an exact 1D flow it is zero, so what it shows is the growth of a 2D mode from
round-off.

    python docs/verification/p2_transverse_mode.py OUT [--U 0.72] [--n 3000] [--t-end 1.5]
        [--variants base kernel volume pdv h1.1 ig inert]

Each variant's run is kept in OUT/NAME and reused when there.  Figure: OUT/transverse_mode.png;
table: OUT/transverse_mode.csv.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import numpy as np

from detsph import Simulation, load_deck
from detsph.io import read_run
from detsph.workflows.verify import al_screen_state

#: the screen of a self-impact: the explosive's own reactant at rest density and zero energy
SELF_SCREEN = ("materials.screen.from='lx17-reactant'", "regions.0.density='1.905 g/cm3'",
               "regions.0.energy='0 kJ/g'")

#: one row of particles across the strip, periodic in y in place of the two walls
ONE_ROW = ("domain.rows=1", "boundary.bottom='periodic'", "boundary.top='periodic'")

#: name -> (explosive's material set, deck overrides, label)
VARIANTS = {
    "base": ("tatb-mk", (), "MK-R (tatb-mk), the deck (corrected gradient)"),
    "kernel": ("tatb-mk", ("sph.gradient='kernel'",), "MK-R, the paper's kernel gradient"),
    "volume": ("tatb-mk", ("sph.continuity='volume'",), "MK-R, volume-form continuity"),
    "pdv": ("tatb-mk", ("sph.energy='pdv'",), "MK-R, P_i-only energy"),
    "h1.1": ("tatb-mk", ("sph.h_factor=1.1",), "MK-R, h = 1.1 dx"),
    "ig": ("lx17-ig1997", (), "I&G (lx17-ig1997), the deck"),
    "inert": ("lx17-reactant", (), "inert reactant (lx17-reactant), the deck"),
    "inert-h1.1": ("lx17-reactant", ("sph.h_factor=1.1",), "inert reactant, h = 1.1 dx"),
    "h1.5": ("tatb-mk", ("sph.h_factor=1.5",), "MK-R, h = 1.5 dx"),
    "inert-h1.5": ("lx17-reactant", ("sph.h_factor=1.5",), "inert reactant, h = 1.5 dx"),
    "h2.0": ("tatb-mk", ("sph.h_factor=2.0",), "MK-R, h = 2 dx"),
    "inert-h2.0": ("lx17-reactant", ("sph.h_factor=2.0",), "inert reactant, h = 2 dx"),
    "rows8": ("tatb-mk", ("domain.rows=8",), "MK-R, eight rows across the strip"),
    # one row, periodic across: every particle's column of images moves with it, so no
    # mode across the strip at the wall's scale is left (section 11's test of x* at 0.72 km/s)
    "rows1": ("tatb-mk", ONE_ROW, "MK-R, one row, periodic across the strip"),
    "ig-rows1": ("lx17-ig1997", ONE_ROW, "I&G, one row, periodic across the strip"),
    "inert-rows1": ("lx17-reactant", ONE_ROW, "inert reactant, one row, periodic across"),
    # the screen made of the explosive too, at 1.86 km/s: the same 0.93 km/s and 8.3 GPa
    # behind the shocks as the Al screen at 0.72 km/s, and no density jump at the contact
    "self": ("lx17-reactant", (*SELF_SCREEN, "regions.0.velocity=['1.86 km/s', '0 km/s']"),
             "inert self-impact (the screen of the explosive too, 1.86 km/s)"),
    "self-weak": ("lx17-reactant", (*SELF_SCREEN, "regions.0.velocity=['0.93 km/s', '0 km/s']"),
                  "inert self-impact at 0.93 km/s (3.5 GPa)"),
    "self-cfl0.15": ("lx17-reactant", (*SELF_SCREEN, "regions.0.velocity=['1.86 km/s', '0 km/s']",
                                       "time.cfl=0.15"),
                     "inert self-impact, 1.86 km/s, time step halved (cfl 0.15)"),
}
#: the materials whose |v_y| a variant tracks (default: the explosive)
TRACKED = {k: ("he", "screen") for k in ("self", "self-weak", "self-cfl0.15")}


def run(out: Path, name: str, U: float, n: int, t_end: float) -> Path:
    folder = out / name
    if (folder / "manifest.json").exists():
        return folder
    material, sets, _ = VARIANTS[name]
    st = al_screen_state(U)
    prob = load_deck("p2", [
        f"resolution.n={n}", f"materials.he.from='{material}'", "output.every='0.25 us'",
        f"regions.0.density='{st['density']} g/cm3'", f"regions.0.energy='{st['energy']} kJ/g'",
        f"regions.0.velocity=['{U} km/s', '0 km/s']", f"time.end='{t_end} us'", *sets])
    Simulation(prob).run(folder, progress=False)
    return folder


def contact_mode(s, row_ids: np.ndarray, depth: float = 0.1) -> float:
    """The largest two-particle (2 dx) oscillation of the pressure, |p_k - (p_k-1 + p_k+1)/2|,
    along one row of the explosive (the particles ``row_ids``, a lattice row at the start),
    within ``depth`` mm of the screen-explosive contact (GPa)."""
    x, mat = s["x"], s["material"]
    he = mat == s.material_names.index("he")
    contact = x[~he, 0].max()
    row = np.isin(s["id"], row_ids)
    o = np.argsort(x[row, 0])
    xs, ps = x[row, 0][o], s["p"][row][o]
    d = np.abs(ps[1:-1] - 0.5 * (ps[:-2] + ps[2:]))
    near = xs[1:-1] - contact < depth
    return float(d[near].max()) if near.any() else 0.0


def history(folder: Path, t_end: float, tracked: tuple[str, ...] = ("he",)
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, the largest |v_y| of the ``tracked`` materials, ``contact_mode``) over the run's
    snapshots up to t_end."""
    t, vy, pm = [], [], []
    row_ids = None
    for s in read_run(folder).snapshots:
        if row_ids is None:  # the explosive's lattice row nearest the strip's middle
            he0 = s["material"] == s.material_names.index("he")
            ys = np.unique(s["x"][he0, 1])
            y_mid = ys[np.argmin(np.abs(ys - 0.5 * (ys.min() + ys.max())))]
            row_ids = s["id"][he0 & (s["x"][:, 1] == y_mid)]
        if s.t > t_end + 1e-9:
            break
        sel = np.isin(s["material"], [s.material_names.index(m) for m in tracked])
        t.append(s.t)
        vy.append(float(np.abs(s["v"][sel, 1]).max()))
        pm.append(contact_mode(s, row_ids))
    return np.array(t), np.array(vy), np.array(pm)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--U", type=float, default=0.72)
    ap.add_argument("--n", type=int, default=3000)
    ap.add_argument("--t-end", type=float, default=1.5)
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    rows = {}
    for name in a.variants:
        rows[name] = history(run(a.out, name, a.U, a.n, a.t_end), a.t_end,
                             TRACKED.get(name, ("he",)))
    times = rows[a.variants[0]][0]
    with open(a.out / "transverse_mode.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_us", *[f"max_abs_vy_{k}_km_s" for k in rows],
                    *[f"contact_p_mode_{k}_GPa" for k in rows]])
        for k, t in enumerate(times):
            w.writerow([f"{t:g}", *[f"{v[c][k]:.4e}" if k < len(v[c]) else "" for c in (1, 2)
                                    for v in rows.values()]])
    for c, what in ((1, "largest |v_y| of the explosive (km/s)"),
                    (2, "2 dx pressure oscillation within 0.1 mm of the contact (GPa)")):
        print(what)
        print("t (us)  " + "  ".join(f"{k:>9}" for k in rows))
        for k, t in enumerate(times):
            print(f"{t:6.2f}  " + "  ".join(f"{v[c][k]:9.2e}" if k < len(v[c]) else " " * 9
                                            for v in rows.values()))
    print("growth rate of |v_y| from 0.75 to 1.25 us (1/us):  " + "  ".join(
        f"{k} {np.log(v[1][5] / v[1][3]) / (v[0][5] - v[0][3]):.1f}" for k, v in rows.items()
        if len(v[1]) > 5 and v[1][3] > 0))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, (t, vy, _) in rows.items():
        ax.semilogy(t[1:], np.maximum(vy[1:], 1e-16), "o-", ms=3, label=VARIANTS[name][2])
    ax.set_xlabel("t (us)")
    ax.set_ylabel("largest |v_y| in the explosive (km/s)")
    ax.set_title(f"Problem 2 strip, U = {a.U:g} km/s, n = {a.n}: a 2D mode from round-off")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.out / "transverse_mode.png", dpi=120)
    print(f"figure: {a.out / 'transverse_mode.png'}")


if __name__ == "__main__":
    main()
