# Sourced by the GPU machine's scripts (gpu.sh, side_by_side.sh): the carried wheels and a fast
# cudapt build (sm_90 only), each into a --target folder for PYTHONPATH. Run from the repository root.

# install_wheels TARGET DIR...: every wheel of the folders that exist.
install_wheels() {
  local target=$1 dir
  shift
  for dir in "$@"; do
    [ -d "$dir" ] || continue
    python3 -m pip install -q --upgrade --no-index --no-deps --no-compile --no-cache-dir --target "$target" \
      "$dir"/*.whl 2>&1 | grep -v WARNING || true
  done
}

# build_cudapt SOURCE TARGET: the build's log goes to TARGET.log, its tail to the output if it fails.
build_cudapt() {
  CPATH=$PWD/.deps/include CMAKE_PREFIX_PATH=$PWD/.deps python3 -m pip install -q --upgrade \
    --no-build-isolation --no-deps --no-compile --target "$2" -Ccmake.define.CMAKE_CUDA_ARCHITECTURES=90-real \
    -Cbuild-dir="$2-build" "$1" > "$2.log" 2>&1 || { tail -30 "$2.log"; return 1; }
}
