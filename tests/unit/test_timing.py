"""The step profile (``solver.timing``) and the benchmark cases it serves."""

import importlib.util
import time
from pathlib import Path

import numpy as np

from detsph import Simulation
from detsph.deck import problem_from_dict
from detsph.solver.timing import NO_CLOCK, PARTS, StageClock

BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "throughput.py"


def _benchmark():
    spec = importlib.util.spec_from_file_location("throughput", BENCH)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_clock_times_every_part_of_a_reacting_step():
    """On the reacting benchmark case (small), each part the step has is timed, the parts
    add up to no more than the wall time, and the default clock records nothing."""
    bench = _benchmark()
    sim = Simulation(problem_from_dict(bench.deck(40, "reacting")))
    assert sim.stepper.state.clock is NO_CLOCK
    for _ in range(5):
        sim.advance(sim.problem.time.end)
    assert NO_CLOCK.totals == {}
    clock = StageClock()
    sim.stepper.state.clock = clock
    t0 = time.perf_counter()
    while bench._shocked_tatb(sim) < 40:  # run until the booster's shock is in the TATB
        sim.advance(sim.problem.time.end)
    wall = time.perf_counter() - t0
    assert set(clock.totals) == set(PARTS)
    for part in ("neighbours", "ghosts", "rates", "eos", "integrate", "programmed",
                 "kinetics", "checks"):
        assert clock.totals[part] > 0.0, part
    assert sum(clock.totals.values()) <= wall
    # the reacting case is what it says: the booster has burnt, the TATB is shocked
    p = sim.particles
    booster = sim.material_names.index("booster")
    assert np.all(p.W[(p.material == booster) & (p.x[:, 0] < 1.0)] == 0.0)
    assert bench._shocked_tatb(sim) >= 40
