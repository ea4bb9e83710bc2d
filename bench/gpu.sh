#!/usr/bin/env bash
# The GPU machine's entry point: builds cudapt for sm_90 only (fast), then runs the parts asked for,
# each inside what is left of a time budget (default 540 s, under one 10-minute device call), and
# prints a table of the parts last.
#   bash bench/gpu.sh tests bench peer            # or: --part tests,bench,peer [--budget 300]
# Parts: build tests gpu-tests bench bench-box bench-default agreement instructions light-tree adaptive peer traversal viewport
# tradeoff sanitizer profile production; each part's output is also written to $OUT/PART.log. profile: Nsight Compute's
# counters of shade-kernel launches on $PROFILE_SCENE (default materials.json), bench/ncu_shade.sh.
# Carry .deps (GLM headers, ../shared/tools/mitsuba_cornell.py) and .whl (cp312 wheels): made here by
#   bash ../shared/tools/device_prep.sh --peer && cp ../shared/tools/mitsuba_cornell.py .deps/ &&
#   pip download ... tinyobjloader==2.0.0rc13 (see bench/NOTES.md)
# The tradeoff part needs matplotlib, Pillow and flip-evaluator instead of the peer's wheels: carry
# .whl_trade (openexr, tinyobjloader and those), made by
#   pip download --only-binary=:all: --python-version 3.12 --platform manylinux2014_x86_64 \
#     --platform manylinux_2_28_x86_64 --no-deps -d .whl_trade matplotlib contourpy cycler fonttools \
#     kiwisolver packaging pyparsing python-dateutil six pillow flip-evaluator && cp .whl/openexr* .whl/tiny* .whl_trade/
# and the results come back under $OUT/results.
set -euo pipefail
cd "$(dirname "$0")/.."
parts=()
budget=540
while [ $# -gt 0 ]; do
  case "$1" in
    --part) IFS=, read -r -a more <<< "$2"; parts+=("${more[@]}"); shift 2 ;;
    --budget) budget=$2; shift 2 ;;
    *) parts+=("$1"); shift ;;
  esac
done
began=$(date +%s)
export PYTHONUNBUFFERED=1
source bench/gpu_build.sh
install_wheels /tmp/site .whl .whl_trade
export PYTHONPATH=/tmp/site
start=$(date +%s)
build_cudapt . /tmp/site || exit 1
echo "build: $(( $(date +%s) - start )) s"
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader
python3 -m cudapt info
pytest_part() {
  local rc=0
  python3 -m pytest -q -rf -p no:cacheprovider "$@" > "${OUT:-/tmp}/pytest.log" 2>&1 || rc=$?
  tail -25 "${OUT:-/tmp}/pytest.log"
  return $rc
}
run_part() {
  case "$1" in
    build) ;;  # done above
    tests) pytest_part tests/gpu tests/numerics tests/core ;;
    gpu-tests) pytest_part tests/gpu ;;
    bench) python3 bench/gpu_bench.py ;;
    bench-box) python3 bench/gpu_bench.py --only mitsuba_cornell.json ;;
    bench-default) python3 bench/gpu_bench.py --switch default ;;
    agreement) python3 bench/backend_agreement.py --random-programs 3 scenes/*.json ;;
    instructions) python3 bench/instruction_agreement.py ;;
    light-tree) (cd bench && python3 light_tree.py --device cuda --res 1024 --spp 64) ;;
    adaptive) python3 bench/adaptive.py --device cuda --res 1024 ${ADAPTIVE_SCENES:+--scenes "$ADAPTIVE_SCENES"} ;;
    peer) python3 bench/gpu_bench.py --peer ;;
    traversal) python3 bench/traversal_bench.py ;;
    viewport) python3 bench/viewport_native.py --device cuda ;;
    production) (cd bench && python3 production.py --peer --scale "${PRODUCTION_SCALE:-1.0}") ;;
    profile) bash bench/ncu_shade.sh /tmp/site "${PROFILE_SCENE:-materials.json}" ;;
    tradeoff) python3 bench/tradeoff.py --device cuda --out "${OUT:-bench/results}/results" | tail -5 ;;
    sanitizer)
      local sanitizer tool
      sanitizer=$(command -v compute-sanitizer || echo /usr/local/cuda/bin/compute-sanitizer)
      for tool in memcheck racecheck; do
        "$sanitizer" --tool "$tool" --error-exitcode 3 python3 bench/gpu_sanitize.py 2>&1 | tail -4
        echo "compute-sanitizer $tool: exit ${PIPESTATUS[0]}"
      done ;;
    *) echo "unknown part $1"; return 2 ;;
  esac
}
summary="| part | status | seconds |\n| --- | --- | --- |"
for part in "${parts[@]}"; do
  left=$(( budget - ($(date +%s) - began) ))
  if [ "$left" -le 5 ]; then
    summary+="\n| $part | skipped: budget spent | 0 |"
    continue
  fi
  t0=$(date +%s)
  export -f run_part pytest_part
  status=ok
  # Each part's whole output is kept under $OUT (the call's reply keeps only its last 12,000 characters).
  set +e
  timeout "$left" bash -c "run_part $part" 2>&1 | tee "${OUT:-/tmp}/$part.log" | tail -40
  rc=${PIPESTATUS[0]}
  set -e
  [ "$rc" = 0 ] || status="exit $rc"
  [ "$status" = "exit 124" ] && status="stopped at the budget"
  summary+="\n| $part | $status | $(( $(date +%s) - t0 )) |"
done
echo
echo -e "$summary"
