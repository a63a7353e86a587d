"""SPH against the 1D grid code on problem 2, tracer by tracer: ``detsph study p2-tracers``.

For each screen velocity U the problem-2 deck runs in SPH and in the 1D Lagrangian grid code
(``reference.lagrange1d``; same deck, EOS, mixture and kinetics modules) with Lagrangian
tracers at fixed depths in the explosive (``analysis.tracers``).  Written to ``out``:

- ``tracers.csv``: every tracer's history in both codes (SPH at every step, the grid every
  0.002 us) (p, rho, rho_r, W, the total rate and,
  for Lee-Tarver kinetics, the ignition, growth and completion terms apart);
- ``fronts.csv``: the shock-front trajectory of both codes (``analysis.popplot.FrontRecorder``:
  the SPH's after every step, the grid's every 0.002 us) and ``xstar.csv``: the run distance x*
  of both codes and their ratio;
- ``tracers_U<U>.png``: p, rho_r, F = 1 - W and the burned fraction each I&G term gave, against
  the time since the shock's arrival, per depth; ``profile_U<U>.png``: p, rho and F along x in
  both codes at a fixed time.

Study options (``--set``): ``velocities=[...]`` (km/s, default 0.85 and 1.0), ``depths=[...]``
(mm from the screen/HE interface, default 0.5, 1, 2, 4), ``profile_time=...`` (us, default
0.3), ``kinetics=...`` (a material set, default ``lx17-ig1997``), ``end=...`` (us, default
2.5: long enough to see both transitions and 1 us of detonation); the rest go to the deck
(``resolution.n=...``, ``sph.beta=...``).  The diagnosis it was built for is
docs/verification/p2_sph_vs_grid.md.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..analysis.popplot import FrontRecorder, run_distance
from ..analysis.tracers import COLUMNS, Tracers, columns
from ..deck import load_deck, split_options
from ..materials import get as get_material
from ..plots import tracer_comparison
from ..reference.lagrange1d import Lagrange1D
from ..solver.simulation import Simulation
from .executor import Executor, Task
from .p2 import P2_INTERFACE, al_screen_state

OPTIONS = ("velocities", "depths", "profile_time", "kinetics", "end")
DEFAULTS = {"velocities": (0.85, 1.0), "depths": (0.5, 1.0, 2.0, 4.0), "profile_time": 0.3,
            "kinetics": "lx17-ig1997", "end": 2.5}
#: sampling interval of the profiles (us); the SPH tracers and front are read at every
#: step, the grid's every ``GRID_EVERY`` us (about two of its steps at n = 3000)
EVERY = 0.01
GRID_EVERY = 0.002


def compare_sets(U: float, material: str, end: float, deck_sets: list[str]) -> list[str]:
    st = al_screen_state(U)
    return [f"materials.he.from='{material}'", f"regions.0.density='{st['density']} g/cm3'",
            f"regions.0.energy='{st['energy']} kJ/g'",
            f"regions.0.velocity=['{U} km/s', '0 km/s']", f"time.end='{end} us'",
            f"output.every='{EVERY} us'", *deck_sets]


def run_pair(sets: list[str], points, profile_time: float, d_cj: float) -> dict:
    """Both codes on one deck: tracer tables, front trajectories, x*, the profiles at
    ``profile_time`` (a task of ``workflows.executor``)."""
    prob = load_deck("p2", sets)
    dx = prob.domain.dx
    out: dict = {"n": round((prob.domain.x[1] - prob.domain.x[0]) / dx)}
    times = [t for t in prob.output.times if t > 1e-12]
    # grid: the tracers every GRID_EVERY, the fronts at the output times (EVERY)
    g = Lagrange1D(prob)
    tg = Tracers.in_grid(g, points)
    fg = FrontRecorder(dx)
    snaps = []
    for t in times:
        while g.t < t - 1e-12:
            g.advance_to(min(t, g.t + GRID_EVERY))
            tg.sample_grid(g)
            fg.sample(g)
        snaps.append(g.profile().to_snapshot())
    out["grid"] = _summary(tg, fg, snaps, profile_time, d_cj)
    # SPH: in memory, tracers and fronts at every output time
    sim = Simulation(prob)
    ts = Tracers.in_particles(sim.particles, points, sim.tables)
    ssnaps = []
    fs = FrontRecorder(dx)

    def monitor(s):  # after every step: the tracers and the front; profiles at the outputs
        ts.sample_sph(s)
        fs(s)
        if len(ssnaps) < len(times) and s.t >= times[len(ssnaps)] - 1e-9:
            p = s.particles
            ssnaps.append(_Snap(s.t, p.x.copy(), p.p.copy(), p.rho.copy(), p.W.copy(),
                                p.material.copy()))

    sim.run(None, progress=False, monitor=monitor)
    out["sph"] = _summary(ts, fs, ssnaps, profile_time, d_cj)
    return out


class _Snap:
    """The fields of one SPH state the comparison reads (a snapshot kept in memory)."""

    def __init__(self, t, x, p, rho, W, material):
        self.t, self.x, self.p, self.rho, self.W, self.material = t, x, p, rho, W, material


def _summary(tr: Tracers, front: FrontRecorder, snaps, profile_time: float,
             d_cj: float) -> dict:
    t, x = front.trajectory()
    rd = run_distance(t, x, P2_INTERFACE, d_cj)
    s = min(snaps, key=lambda q: abs(q.t - profile_time))
    o = np.argsort(s.x[:, 0])
    return {"tracers": tr.rows, "front": np.column_stack([t, x]),
            "xstar": rd.xstar, "tstar": rd.tstar,
            "profile": np.column_stack([s.x[o, 0], s.p[o], s.rho[o], 1.0 - s.W[o]]),
            "profile_t": s.t}


def study_p2_tracers(out: Path, overrides: list[str] | None = None, progress: bool = True,
                     executor: Executor | None = None) -> list[dict]:
    """The tracer comparison of SPH and the grid code (module docstring); one row per U."""
    out = Path(out).absolute()
    out.mkdir(parents=True, exist_ok=True)
    executor = executor or Executor()
    given, deck_sets = split_options(overrides, OPTIONS)
    opts = {**DEFAULTS, **given}
    velocities = [float(u) for u in opts["velocities"]]
    depths = [float(d) for d in opts["depths"]]
    points = [(P2_INTERFACE + d, 0.0) for d in depths]
    material = str(opts["kinetics"])
    d_cj = float(get_material(material).burn.D)
    tasks = [Task(f"U{U:g}", run_pair, (compare_sets(U, material, float(opts["end"]), deck_sets),
                                        points, float(opts["profile_time"]), d_cj))
             for U in velocities]
    results = executor.run(tasks)
    rows = []
    with (out / "tracers.csv").open("w", newline="") as ft, \
            (out / "fronts.csv").open("w", newline="") as ff:
        wt, wf = csv.writer(ft), csv.writer(ff)
        wt.writerow(["U_kms", "code", *COLUMNS])
        wf.writerow(["U_kms", "code", "t_us", "x_front_mm"])
        for U, res in zip(velocities, results, strict=True):
            for code in ("grid", "sph"):
                for r in res[code]["tracers"]:
                    wt.writerow([U, code, *(f"{v:.9g}" for v in r)])
                for t, x in res[code]["front"]:
                    wf.writerow([U, code, f"{t:.6g}", f"{x:.6g}"])
            n = res["n"]
            rows.append({"U_kms": U, "n": n, "xstar_grid_mm": res["grid"]["xstar"],
                         "xstar_sph_mm": res["sph"]["xstar"],
                         "ratio": res["sph"]["xstar"] / res["grid"]["xstar"]})
            tables = {code: columns(res[code]["tracers"]) for code in ("grid", "sph")}
            tracer_comparison(tables, depths, {code: res[code] for code in ("grid", "sph")},
                              out / f"tracers_U{U:g}.png",
                              out / f"profile_U{U:g}.png",
                              f"Problem 2, U = {U:g} km/s, n = {n}, {material}")
    with (out / "xstar.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return rows

