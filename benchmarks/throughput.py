"""Throughput benchmark: particle-updates per second on a 2D detonation problem.

One update = one particle advanced one full step (both predictor-corrector stages, EOS, burn,
ghost refresh and neighbour upkeep included).  The problem is a square block of the problem-1
HE (>= 200 000 particles by default) lit by a point detonator in one corner, rigid walls on the
two sides through the corner and free surfaces on the others, so the measured steps include
burning, shocked and quiet material.  Target: >= 1.0e6 updates/s with 2 threads on a 2-core
machine.

    python benchmarks/throughput.py [--side 450] [--steps 40] [--threads 1 2]
"""

from __future__ import annotations

import argparse
import time

import numba

from detsph import Simulation
from detsph.deck import problem_from_dict


def deck(side: int) -> dict:
    return {
        "problem": {"name": "throughput"},
        "time": {"end": "100 us"},
        "resolution": {"n": side},
        "domain": {"x": ["0 mm", "45 mm"], "y": ["0 mm", "45 mm"]},
        "boundary": {"left": "wall", "bottom": "symmetry", "right": "free", "top": "free"},
        "sph": {"alpha": 1.0, "beta": 1.0, "h_factor": 1.33},
        "materials": {"he": {"from": "he-p1"}},
        "regions": [{"material": "he"}],
        "detonators": [{"type": "point", "point": ["0 mm", "0 mm"], "time": "0 us"}],
    }


def measure(side: int, steps: int, warmup: int) -> tuple[int, float]:
    sim = Simulation(problem_from_dict(deck(side)))
    for _ in range(warmup):  # compile and start the detonation
        sim.advance(sim.problem.time.end)
    t0 = time.perf_counter()
    for _ in range(steps):
        sim.advance(sim.problem.time.end)
    wall = time.perf_counter() - t0
    return sim.particles.n, sim.particles.n * steps / wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--side", type=int, default=450, help="particles along each side")
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--warmup", type=int, default=60)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    a = ap.parse_args()
    for nt in a.threads:
        numba.set_num_threads(min(nt, numba.config.NUMBA_NUM_THREADS))
        n, ups = measure(a.side, a.steps, a.warmup)
        print(f"threads {nt}: {n} particles, {ups:.3e} particle-updates/s")


if __name__ == "__main__":
    main()
