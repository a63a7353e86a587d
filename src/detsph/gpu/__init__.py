"""The GPU backend: the whole time step on one NVIDIA GPU through numba-cuda
(docs/architecture.md, "the GPU backend").

Selected by ``[run] device = "gpu"`` in a deck or ``detsph run DECK --device gpu``.  The state
lives on the device between steps (``gpu.stages``); the kernels (``gpu.kernels``) call the
same per-particle functions as the CPU backend (the kernel, the viscosity and the pair body of
``hydro.classic``, ``eos.update_one`` with the mixture solve, ``burn.kinetics.react_one``,
``burn.programmed.light_one``, the integrator's ``advance_one``): one source, compiled for
the CPU by Numba and for the GPU by numba-cuda.

numba-cuda is an optional dependency (``pip install "detsph[gpu]"``); nothing here is
imported by the CPU backend.  Without a GPU the kernels run under numba-cuda's simulator
(``NUMBA_ENABLE_CUDASIM=1``, pure Python, for tests on small cases only).
"""

from __future__ import annotations

import os

from ..errors import DeviceError

INSTALL = 'pip install "detsph[gpu]"'


def simulator() -> bool:
    """Whether numba-cuda runs its CPU simulator (``NUMBA_ENABLE_CUDASIM=1``)."""
    return os.environ.get("NUMBA_ENABLE_CUDASIM", "0").strip() not in ("", "0")


def require():
    """numba's ``cuda`` module with a usable device (or the simulator); otherwise a
    :class:`DeviceError` that names what is missing."""
    try:
        from numba import cuda
    except ImportError as exc:  # pragma: no cover - numba without its CUDA target
        raise DeviceError(f"--device gpu needs numba-cuda, which is not installed "
                          f"({exc}); install it with {INSTALL}") from None
    if not hasattr(cuda, "jit"):
        raise DeviceError(f"--device gpu needs numba-cuda; install it with {INSTALL}")
    if simulator():
        return cuda
    try:
        import numba_cuda  # noqa: F401  (the maintained CUDA target, not numba's old one)
    except ImportError:
        raise DeviceError(f"--device gpu needs the numba-cuda package (numba's built-in CUDA "
                          f"target is deprecated); install it with {INSTALL}") from None
    try:
        ok = cuda.is_available()
    except Exception as exc:  # noqa: BLE001 - the driver's own words are the message
        ok, why = False, str(exc)
    else:
        why = "no CUDA driver or no NVIDIA GPU was found"
    if not ok:
        raise DeviceError(f"--device gpu: {why.strip() or 'no usable CUDA device'}. Run on a "
                          "machine with an NVIDIA GPU and its driver, or use --device cpu")
    return cuda
