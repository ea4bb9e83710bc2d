#!/usr/bin/env bash
# One change measured against an older tree on the same GPU in the same call: both are built in
# parallel (sm_90 only), then each scene's rows are timed alternately, this tree first.
#   here:   bash bench/side_by_side.sh --prepare REV      # the older tree into bench/.baseline (ignored)
#   device: bash bench/side_by_side.sh [--tests] [--identical] [--profile] [--rounds N] SCENE.json ...
#           (carry .deps, .whl, bench/.baseline)
# Rows: $SWITCHES (comma-separated gpu_bench switch names; default "default,material queues").
# --profile: Nsight Compute's counters of a few shade-kernel launches of each tree (the first scene,
# the first row's switch): instructions, divergence, memory traffic, occupancy, to say where a difference in time goes.
# --identical: every scene rendered small under several schedules by both trees (bench/image_digest.py), and
# whether the images are the same bit for bit ($DIGEST_SET: settings every one of those renders takes, e.g.
# "light_tree=off").
set -uo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = --prepare ]; then
  rm -rf bench/.baseline && mkdir -p bench/.baseline
  git archive "$2" CMakeLists.txt pyproject.toml core bindings addon LICENSE README.md | tar -x -C bench/.baseline
  echo "bench/.baseline: $(git rev-parse --short "$2")"
  exit 0
fi
tests=0 identical=0 profile=0 rounds=1 scenes=()
while [ $# -gt 0 ]; do
  case "$1" in
    --tests) tests=1; shift ;;
    --identical) identical=1; shift ;;
    --profile) profile=1; shift ;;
    --rounds) rounds=$2; shift 2 ;;
    *) scenes+=("$1"); shift ;;
  esac
done
export PYTHONUNBUFFERED=1
source bench/gpu_build.sh
install_wheels /tmp/wheels .whl
t0=$(date +%s)
build_cudapt bench/.baseline /tmp/site_base & base=$!
build_cudapt . /tmp/site_new || exit 1
wait "$base" || exit 1
echo "builds: $(( $(date +%s) - t0 )) s"
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
if [ "$tests" = 1 ]; then
  PYTHONPATH=/tmp/site_new:/tmp/wheels python3 -m pytest -q -rf -p no:cacheprovider tests/gpu 2>&1 | tee "${OUT:-/tmp}/gpu_pytest.log" | tail -25
fi
if [ "$identical" = 1 ]; then
  for which in new base; do
    PYTHONPATH=/tmp/site_$which:/tmp/wheels python3 bench/image_digest.py ${DIGEST_SET:+--set $DIGEST_SET} "${scenes[@]}" > "${OUT:-/tmp}/digest_$which.txt" 2>&1
  done
  if diff "${OUT:-/tmp}/digest_new.txt" "${OUT:-/tmp}/digest_base.txt"; then
    echo "images: identical to the baseline's ($(wc -l < "${OUT:-/tmp}/digest_new.txt") renders)"
  else
    echo "images: DIFFERENT from the baseline's (lines above: < this tree, > baseline)"
  fi
fi
IFS=, read -r -a rows <<< "${SWITCHES:-default,material queues}"
switch_args=()
for row in "${rows[@]}"; do switch_args+=(--switch "$row"); done
for scene in "${scenes[@]}"; do
  for round in $(seq "$rounds"); do
    for which in new base; do
      echo "== $which $scene (round $round)" | tee -a "${OUT:-/tmp}/timing.log"
      PYTHONPATH=/tmp/site_$which:/tmp/wheels python3 bench/gpu_bench.py --only "$scene" "${switch_args[@]}" |
        grep "^| [a-z]" | tee -a "${OUT:-/tmp}/timing.log"
    done
  done
done
[ "$profile" = 1 ] || exit 0
scene=${scenes[0]}
for which in new base; do
  echo "== profile $which $scene (${rows[0]})" | tee -a "${OUT:-/tmp}/profile.log"
  bash bench/ncu_shade.sh /tmp/site_$which "$scene" "${rows[0]}" | tee -a "${OUT:-/tmp}/profile.log"
done
