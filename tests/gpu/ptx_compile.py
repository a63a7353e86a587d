"""Compile every GPU kernel to PTX for a compute capability, with the argument types a
simulated run recorded (``tests/gpu/test_backend.py``), without a GPU: numba-cuda's compiler and
NVVM need no device.  Prints one line per kernel signature and exits non-zero on any failure.

    python tests/gpu/ptx_compile.py SIGNATURES.pkl [MAJOR MINOR]
"""

import os
import pickle
import sys
import time
import traceback
from types import SimpleNamespace

os.environ["NUMBA_ENABLE_CUDASIM"] = "0"

import numba.cuda.dispatcher as dispatcher  # noqa: E402
from numba import cuda  # noqa: E402

cc = (int(sys.argv[2]), int(sys.argv[3])) if len(sys.argv) > 3 else (9, 0)
# the Numba functions a kernel calls are compiled for "the current device": name one
dispatcher.get_current_device = lambda: SimpleNamespace(compute_capability=cc)

from detsph.gpu import kernels  # noqa: E402

with open(sys.argv[1], "rb") as fh:
    sigs = pickle.load(fh)
bad = 0
for name, sig in sorted(sigs, key=lambda s: s[0]):
    t0 = time.perf_counter()
    try:
        ptx, _ = cuda.compile_ptx(kernels.KERNELS[name].py_func, sig, cc=cc)
        print(f"ok {name} sm_{cc[0]}{cc[1]} {len(ptx)} bytes {time.perf_counter() - t0:.1f} s")
    except Exception:  # noqa: BLE001 - report every kernel, then fail
        bad += 1
        print(f"FAILED {name} {sig}")
        traceback.print_exc()
sys.exit(1 if bad else 0)
