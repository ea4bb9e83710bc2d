#!/usr/bin/env bash
# Nsight Compute's counters of a few shade-kernel launches (instructions, divergence, memory traffic, local
# memory, occupancy, registers), to say where shading's time goes. GPU machine only.
#   bash bench/ncu_shade.sh SITE_PACKAGES SCENE.json [SWITCH]    (SWITCH: a gpu_bench switch, default "default")
set -uo pipefail
cd "$(dirname "$0")/.."
site=$1 scene=$2 switch=${3:-default}
metrics=gpu__time_duration.sum,sm__inst_executed.sum,smsp__thread_inst_executed.sum,launch__registers_per_thread
metrics+=,sm__warps_active.avg.pct_of_peak_sustained_active,dram__bytes_read.sum,dram__bytes_write.sum
metrics+=,l1tex__t_sectors_pipe_lsu_mem_global_op_ld.sum,l1tex__t_sectors_pipe_lsu_mem_local_op_ld.sum
metrics+=,l1tex__t_sectors_pipe_lsu_mem_local_op_st.sum,launch__occupancy_limit_registers
ncu=$(command -v ncu || echo /usr/local/cuda/bin/ncu)
PYTHONPATH=$site:/tmp/wheels timeout 240 "$ncu" --clock-control none -k regex:shade_kernel \
  --launch-skip 40 --launch-count 4 --metrics "$metrics" \
  python3 bench/gpu_bench.py --only "$scene" --switch "$switch" 2>&1 | grep -E "shade_kernel|__" | head -70
