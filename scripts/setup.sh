#!/usr/bin/env bash
# Everything a fresh Debian machine needs to build and test cudapt: GLM headers and Intel Embree (the CPU's
# mesh BVHs) from Debian, then the package (built by scikit-build-core; the CUDA backend is compiled when
# nvcc is on PATH) with its Python dependencies and the test tools.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -f /usr/include/glm/glm.hpp ] || [ ! -f /usr/include/embree3/rtcore.h ]; then
  if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq libglm-dev libembree-dev >/dev/null
fi
# The build tools first, then the package without build isolation: an isolated build records its
# throw-away tool paths, so scikit-build-core would wipe build/ and recompile the CUDA code on the next
# build (scripts/build_extension.py's wheel reuses this one's build folder).
python3 -m pip install -q --disable-pip-version-check "scikit-build-core>=0.10" "pybind11>=2.12" "cmake>=3.24" ninja
python3 -m pip install -q --disable-pip-version-check --no-build-isolation ".[test]"
