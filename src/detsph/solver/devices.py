"""The stepper of a problem's compute device (``[run] device``, docs/architecture.md): the CPU
stepper (``solver.stepper``) or the GPU backend's (``detsph.gpu.stages``).  numba-cuda is an
optional dependency, so the GPU backend is imported only when a problem asks for it."""

from __future__ import annotations

from ..particles import Particles
from ..problem import Problem
from .stepper import Stepper
from .tables import MaterialTables


def make_stepper(problem: Problem, particles: Particles,
                 tables: MaterialTables | None = None) -> Stepper:
    """``Stepper`` on the CPU, ``gpu.stages.GpuStepper`` (the same interface) on the GPU."""
    if problem.run.device == "gpu":
        from ..gpu.stages import GpuStepper  # optional: numba-cuda
        return GpuStepper(problem, particles, tables)
    return Stepper(problem, particles, tables)
