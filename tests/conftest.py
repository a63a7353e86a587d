"""Test session set-up: the GPU backend's kernels run under numba-cuda's simulator unless a real
GPU tier is asked for (``DETSPH_TEST_GPU=1``, tests/gpu/README.md).  numba reads the switch when
it is first imported, so it is set here, before any test module imports detsph."""

import os

if os.environ.get("DETSPH_TEST_GPU", "0") in ("", "0"):
    os.environ.setdefault("NUMBA_ENABLE_CUDASIM", "1")
