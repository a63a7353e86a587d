"""Problem 2 without the strip's 2D mode: SPH x* on one row, periodic across the strip
(docs/verification/p2_sph_vs_grid.md §14).

The deck's strip is four rows between two rigid walls, and a transverse mode of the
compressed lattice grows in it from round-off (§11). On one row with periodic images across
the strip, each particle's column of images moves with it, and no transverse motion is left:
|v_y| stays at round-off (``p2_transverse_mode.py OUT --variants rows1 inert-rows1``). The
flow is then the deck's 1D flow with the same kernel, lattice spacing and scheme along x.

Runs ``detsph.workflows.verify.p2_xstar`` in SPH with the one-row overrides and in the 1D grid
code, and prints one line a point: kinetics, U, n, grid x*, SPH x* on one row, their ratio,
the SPH run's wall reflections (zero: there are no walls) and the wall time.  With ``--rows4``
it runs the deck's four-row strip too (the verify block's SPH runs), and prints that x* and
its reflections beside.

    python docs/verification/p2_one_row.py [--materials lx17-ig1997 tatb-mk] [--U 0.72 0.85]
        [--n 1500 3000 6000] [--rows4]
"""

from __future__ import annotations

import argparse
import time

from p2_transverse_mode import ONE_ROW  # this folder's script: the same one-row overrides

from detsph.workflows.verify import p2_xstar


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--materials", nargs="+", default=["lx17-ig1997", "tatb-mk"])
    ap.add_argument("--U", nargs="+", type=float, default=[0.72, 0.85])
    ap.add_argument("--n", nargs="+", type=int, default=[1500, 3000, 6000])
    ap.add_argument("--rows4", action="store_true", help="the deck's four-row strip too")
    a = ap.parse_args()
    print("kinetics U n grid_x* sph1row_x* ratio reflections"
          + (" sph4row_x* ratio reflections" if a.rows4 else "") + " wall_s")
    for material in a.materials:
        for U in a.U:
            for n in a.n:
                t0 = time.perf_counter()
                grid = p2_xstar(U, n, material=material, code="grid")["xstar"]
                one = p2_xstar(U, n, material=material, sets=ONE_ROW)
                line = (f"{material} {U:g} {n} {grid:.4f} {one['xstar']:.4f} "
                        f"{one['xstar'] / grid:.4f} {one['wall_reflections']}")
                if a.rows4:
                    four = p2_xstar(U, n, material=material)
                    line += (f" {four['xstar']:.4f} {four['xstar'] / grid:.4f} "
                             f"{four['wall_reflections']}")
                print(line, f"{time.perf_counter() - t0:.1f}", flush=True)


if __name__ == "__main__":
    main()
