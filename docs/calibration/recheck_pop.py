"""Re-check a calibration record's Pop-plot fit with today's code (docs/calibration/README.md).

For each record (``tatb-mk.json``, ``hmx-mk.json``) it runs, in the 1D grid code at the
record's n, the MK-R points of the calibrated set at the calibration's screen velocities
(``calibrate.TARGET_VELOCITIES``) and the target Pop plot (``calibrate.target_curve``: the
I&G LX-17 points for TATB, run again here; PBX 9501's fit for HMX), and prints x*, the
target and the RMS of log10 x* against the record's.  Only the Pop-plot half of a
calibration: the critical thickness (the nu search, hours of SPH) is not re-run.

    python docs/calibration/recheck_pop.py [tatb-mk hmx-mk]
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from detsph.workflows.calibrate import TARGET_VELOCITIES, _pop_points, target_curve
from detsph.workflows.executor import Executor

HERE = Path(__file__).parent


def recheck(name: str) -> None:
    rec = json.loads((HERE / f"{name}.json").read_text())
    best = rec["history"][rec["best_iteration"]]
    explosive, n = rec["explosive"], rec["resolution_n"]
    target = "grid" if rec["target"].startswith("model reference") else None
    curve, _, label = target_curve(explosive, target, n=n)
    vel = TARGET_VELOCITIES[explosive]
    P, xs = _pop_points(Path("."), explosive, vel, n, [], "grid", Executor(), False)
    ref = curve(P)
    res = np.log10(xs / ref)
    rms = float(np.sqrt(np.mean(res ** 2)))
    print(f"{name} ({label}), n = {n}: the record's RMS {best['rms_log10']:.4f}, today's "
          f"{rms:.4f}")
    for U, p, x, x0, r, r0 in zip(vel, P, xs, best["xstar_mm"], ref, best["xstar_target_mm"],
                                  strict=True):
        print(f"  U = {U:g} km/s, P = {p:.2f} GPa: x* {x:.3f} mm (record {x0:.3f}), "
              f"target {r:.3f} mm (record {r0:.3f})")


if __name__ == "__main__":
    for name in sys.argv[1:] or ["tatb-mk", "hmx-mk"]:
        recheck(name)
