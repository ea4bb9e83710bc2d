#!/usr/bin/env bash
# Everything a fresh Debian machine needs to build and test cudapt: GLM headers from Debian, then the
# package (built by scikit-build-core; the CUDA backend is compiled when nvcc is on PATH) with its
# Python dependencies and the test tools.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -f /usr/include/glm/glm.hpp ]; then
  if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq libglm-dev >/dev/null
fi
python3 -m pip install -q --disable-pip-version-check ".[test]"
