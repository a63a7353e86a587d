"""What is measured on runs (snapshots of the SPH, or the grid code's profiles dressed as
snapshots).  The exact and reference solutions they are compared with are in
``detsph.reference``.

* :mod:`detsph.analysis.profiles` - column profiles of strip problems, front positions, L1 errors.
* :mod:`detsph.analysis.p1` - problem 1 measured against its exact CJ + Taylor-wave solution.
* :mod:`detsph.analysis.popplot` - shock-front trajectories and the run distance to detonation
  (the Pop plot of problem 2).
* :mod:`detsph.analysis.tracers` - Lagrangian tracers: the histories of material points in SPH
  and in the grid code, with the kinetics terms apart.
* :mod:`detsph.analysis.detonation2d` - detonation and shock fronts on the axis, burned fraction,
  steadiness and dead zones of problems 3-6.
"""

from detsph.analysis.profiles import column_profile, l1_error, leading_crossing

__all__ = ["column_profile", "l1_error", "leading_crossing"]
