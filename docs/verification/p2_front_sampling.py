"""Problem 2 in the 1D grid code: does x* depend on when the front is read?
(docs/verification/p2_sph_vs_grid.md §13).

Runs problem 2 as ``detsph.workflows.verify.p2_xstar`` builds it, in the 1D grid code
(``reference.lagrange1d``), reads the front after every step (``analysis.popplot.FrontRecorder``)
and measures x* from that trajectory and from the same trajectory read every 0.005, 0.01 and
0.02 us (the first step at or after each reading time).  Prints one line a run: kinetics, U,
n, the number of steps read, x* (mm) from every step / 0.005 / 0.01 / 0.02 us, and the wall
time.

    python docs/verification/p2_front_sampling.py [--materials tatb-mk lx17-ig1997]
        [--U 1.35 1.15 0.72] [--n 1500 3000 6000]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from detsph import load_deck
from detsph.analysis.popplot import run_distance
from detsph.workflows.p2 import P2_INTERFACE, al_screen_state, grid_front

D_CJ = 7.58
EVERY = (0.005, 0.01, 0.02)


def trajectory(U: float, n: int, material: str) -> tuple[np.ndarray, np.ndarray]:
    """The grid code's front after every step, to 2 mm from the strip's end or 8 us."""
    st = al_screen_state(U)
    prob = load_deck("p2", [
        f"resolution.n={n}", f"materials.he.from='{material}'", "time.end='8 us'",
        f"regions.0.density='{st['density']} g/cm3'", f"regions.0.energy='{st['energy']} kJ/g'",
        f"regions.0.velocity=['{U} km/s', '0 km/s']"])
    return grid_front(prob)[1].trajectory()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--materials", nargs="+", default=["tatb-mk"])
    ap.add_argument("--U", nargs="+", type=float, default=[1.35, 1.15, 0.72])
    ap.add_argument("--n", nargs="+", type=int, default=[1500, 3000, 6000])
    a = ap.parse_args()
    print("kinetics U n steps x*(every step) " + " ".join(f"x*({e:g} us)" for e in EVERY))
    for material in a.materials:
        for U in a.U:
            for n in a.n:
                t0 = time.perf_counter()
                t, x = trajectory(U, n, material)
                xs = [run_distance(t, x, P2_INTERFACE, D_CJ).xstar]
                for every in EVERY:
                    idx = np.unique(np.searchsorted(t, np.arange(t[0], t[-1], every)))
                    xs.append(run_distance(t[idx], x[idx], P2_INTERFACE, D_CJ).xstar)
                print(material, U, n, t.size, " ".join(f"{v:.4f}" for v in xs),
                      f"{time.perf_counter() - t0:.1f} s", flush=True)


if __name__ == "__main__":
    main()
