#!/usr/bin/env bash
# The native core alone (no Python, no CUDA) under AddressSanitizer and UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build/sanitize -G Ninja -DCUDAPT_CUDA=OFF -DCUDAPT_PYTHON=OFF -DCUDAPT_SANITIZE=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build build/sanitize
./build/sanitize/sanitize_test
