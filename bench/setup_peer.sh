#!/usr/bin/env bash
# Installs the peer renderer for bench/cpu_bench.py: Mitsuba 3.9.1 and Dr.Jit 1.5.0 from PyPI, and LLVM 19
# (Dr.Jit's LLVM backend needs it; Debian 12 ships it as libllvm19) unpacked into bench/.peer/.
# Prints the DRJIT_LIBLLVM_PATH to export.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
python3 -m pip install -q --disable-pip-version-check mitsuba==3.9.1 drjit==1.5.0
mkdir -p "$here/.peer" && cd "$here/.peer"
if [ ! -f llvm/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1 ]; then
  apt-get download libllvm19 >/dev/null 2>&1 || { apt-get update -qq && apt-get download libllvm19 >/dev/null; }
  dpkg -x libllvm19_*.deb llvm
fi
echo "$here/.peer/llvm/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1"
