#!/usr/bin/env bash
# The GPU machine's entry point: builds cudapt for sm_90 only (fast), then runs the parts asked for.
#   bash bench/gpu.sh tests bench peer
# Carry .deps (GLM headers, ../shared/tools/mitsuba_cornell.py) and .whl (cp312 wheels): made here by
#   bash ../shared/tools/device_prep.sh --peer && cp ../shared/tools/mitsuba_cornell.py .deps/ &&
#   pip download ... tinyobjloader==2.0.0rc13 (see bench/NOTES.md)
set -euo pipefail
cd "$(dirname "$0")/.."
export PYTHONUNBUFFERED=1
python3 -m pip install -q --upgrade --no-index --no-deps --no-compile --no-cache-dir --target /tmp/site .whl/*.whl 2>&1 | grep -v WARNING || true
export PYTHONPATH=/tmp/site CPATH=$PWD/.deps/include CMAKE_PREFIX_PATH=$PWD/.deps
start=$(date +%s)
python3 -m pip install -q --upgrade --no-build-isolation --no-deps --no-compile --target /tmp/site \
  -Ccmake.define.CMAKE_CUDA_ARCHITECTURES=90-real -Cbuild-dir=/tmp/cudapt-build . 2>&1 | grep -v WARNING || true
echo "build: $(( $(date +%s) - start )) s"
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader
python3 -m cudapt info
for part in "$@"; do
  case "$part" in
    tests) python3 -m pytest -q -p no:cacheprovider tests/gpu tests/numerics tests/core 2>&1 | tail -25 || true ;;
    bench) python3 bench/gpu_bench.py ;;
    bench-box) python3 bench/gpu_bench.py --only mitsuba_cornell.json ;;
    peer) python3 bench/gpu_bench.py --peer ;;
    traversal) python3 bench/traversal_bench.py ;;
    *) echo "unknown part $part"; exit 2 ;;
  esac
done
