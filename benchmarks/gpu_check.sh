#!/usr/bin/env bash
# Issue 13's measurements on a machine with an NVIDIA GPU, in one command (from the repository
# root, with detsph installed: pip install -e ".[test,gpu]"):
#
#     bash benchmarks/gpu_check.sh [OUT]        (default OUT: gpu-check)
#
# 1. stops at once, with the reason, if the GPU backend cannot run here;
# 2. the GPU test tier on the device (tests/gpu at the issue's sizes: n = 300, 100 steps);
# 3. the throughput of both cases at 1e6 and 4e6 particles, GPU beside two CPU threads;
# 4. problem 3 runs 2 and 3 on the GPU (wall times in OUT/p3/*/manifest.json, outcomes in
#    OUT/p3/p3_outcomes.csv and fronts.csv, to set beside docs/problems/p3_outcomes.csv).
# Every step's output goes to OUT/*.txt.
set -euo pipefail
out=${1:-gpu-check}
mkdir -p "$out"
python - <<'PY'
import sys
from detsph.errors import DeviceError
from detsph.gpu import require
try:
    require()
except DeviceError as exc:
    sys.exit(f"gpu_check: {exc}")
print("GPU backend: ok")
PY
(nvidia-smi || true) > "$out/nvidia-smi.txt" 2>&1
DETSPH_TEST_GPU=1 python -m pytest -q tests/gpu 2>&1 | tee "$out/tests.txt"
python benchmarks/throughput.py --device cpu gpu --threads 2 --side 1000 2000 --steps 20 \
    2>&1 | tee "$out/throughput.txt"
detsph study p3 --out "$out/p3" --variants run2 run3 --device gpu 2>&1 | tee "$out/p3.txt"
