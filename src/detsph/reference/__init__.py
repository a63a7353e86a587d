"""What detsph is checked against (docs/method.md §8).

* :mod:`detsph.reference.riemann` - exact ideal-gas Riemann solver (E. F. Toro, *Riemann
  Solvers and Numerical Methods for Fluid Dynamics*, 3rd ed., Springer 2009, ch. 4) and the
  Sod (1978) shock tube.
* :mod:`detsph.reference.cj` - plane Chapman-Jouguet detonation with a Taylor wave in a
  polytropic products gas (G. I. Taylor, Proc. R. Soc. A 200 (1950) 235-247; W. Fickett and
  W. C. Davis, *Detonation*, 1979, ch. 2).
* :mod:`detsph.reference.noh` - the Noh (1987) implosion.
* :mod:`detsph.reference.sedov` - the Sedov blast wave (Kamm & Timmes 2007).
* :mod:`detsph.reference.hugoniot` - shock Hugoniots and CJ states of any detsph EOS.
* :mod:`detsph.reference.lagrange1d` - the 1D Lagrangian grid code, the second code the SPH
  is compared with.
"""

from detsph.reference.cj import PolytropicCJ
from detsph.reference.riemann import (
    riemann_sample,
    riemann_star,
    riemann_wave_speeds,
    sod_exact,
)

__all__ = ["PolytropicCJ", "riemann_sample", "riemann_star", "riemann_wave_speeds", "sod_exact"]
