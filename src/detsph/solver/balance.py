"""The energy balance of a run, one definition for the SPH and the 1D grid code.

Total energy = kinetic + internal - released chemical energy, conserved by the schemes up to
their time-integration error (the SPH) or to round-off (the grid code's compatible update).
The relative error is the drift of the total over max(|E0|, chemical energy released), so a
run whose chemical release dominates is measured against what it released.  A run that starts
with no energy at all (problem 3: everything at rest, e = 0) has neither scale until its first
release is counted; its drift is then measured against the energy it holds, |K| + |I|.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class EnergyBalance:
    """E0 (the total at the start), its scale and the chemical energy released so far."""

    e0: float
    e_scale: float
    released: float = 0.0

    @classmethod
    def start(cls, kinetic: float, internal: float) -> EnergyBalance:
        e0 = kinetic + internal
        return cls(e0=e0, e_scale=abs(e0))

    def add(self, released: float) -> None:
        """Count chemical energy released into internal energy."""
        self.released += released

    def total(self, kinetic: float, internal: float) -> float:
        """Kinetic + internal - released chemical energy."""
        return kinetic + internal - self.released

    def error(self, kinetic: float, internal: float) -> float:
        """Relative drift of the total energy (module docstring)."""
        drift = self.total(kinetic, internal) - self.e0
        scale = max(self.e_scale, self.released)
        if scale == 0.0:  # nothing to measure against yet (module docstring)
            scale = abs(kinetic) + abs(internal)
        return drift / scale if scale > 0.0 else 0.0
