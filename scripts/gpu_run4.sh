#!/usr/bin/env bash
# Session 6's GPU runs (README, "Speed"): Fig. 3 with the line search unrolled and the stream's
# tail on fewer slots, cold and warm cache; the kernel's line-search levers side by side; session
# 5's code on the same card; the benchmark.
# Usage: scripts/gpu_run4.sh OUT fig3|old|more|final|bench
# fig3: Fig. 3 cold and warm (tail_chunk 2048), the levers (scripts/kernel_levers.py s6), then
#   Fig. 3 warm without the tail and with tail_chunk 4096.
# old: the same cold and warm runs with session 5's code (git archive 3361bda mjxwalk sweeps into
#   .old/), tail_chunk unknown to it. bench: `mjxwalk bench` at 2 iterations / 4 line-search.
# more: Fig. 3 cold and warm with the tail halving down to 2048 slots, old, then the kernel at
#   16384 without the compilation cache under three XLA_FLAGS settings (one process each).
#   (Session 6 ran more while the tail halved its slots in three threads: slower, see sweep.tail_size.)
# final: Fig. 3 cold and warm with tail_chunk 2048, warm without it, then bench.
set -u
OUT=${1:?usage: scripts/gpu_run4.sh OUT fig3|old|bench}
MODE=${2:?usage: scripts/gpu_run4.sh OUT fig3|old|bench}
source "$(dirname "$0")/gpu_common.sh"
TAIL=4
levers() { timeout "$1" python3 scripts/kernel_levers.py "$OUT/levers.json" s6 "${@:2}" 2>&1 | grep -v "import warp\|mujoco_warp" | cut -c1-400; }
case $MODE in
  fig3)
    sweep fig3_cold sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 $FAST
    sweep fig3_warm sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 $FAST
    levers 300 1024 4096 16384 65536 131072
    sweep fig3_notail sweeps/fig3.toml 100 chunk=16384 tail_chunk=0 $FAST
    sweep fig3_t4096 sweeps/fig3.toml 100 chunk=16384 tail_chunk=4096 $FAST
    ;;
  old)
    ( cd .old && export MJXWALK_CACHE=/tmp/xla_old && sweep fig3_old_cold sweeps/fig3.toml 100 chunk=16384 $FAST \
      && sweep fig3_old_warm sweeps/fig3.toml 100 chunk=16384 $FAST )
    ;;
  more)
    export MJXWALK_CACHE=/tmp/xla6
    sweep fig3_cold sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 $FAST
    sweep fig3_warm sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 $FAST
    bash "$0" "$OUT" old
    mkdir -p /tmp/flags
    k=0
    for flags in "" "--xla_gpu_enable_command_buffer=FUSION,CUBLAS,CUBLASLT,CUSTOM_CALL,CUDNN,WHILE,CONDITIONAL --xla_gpu_graph_min_graph_size=1" \
                 "--xla_gpu_autotune_level=0"; do
      XLA_FLAGS="$flags" MJXWALK_CACHE=off timeout 90 python3 scripts/kernel_levers.py /tmp/flags/flags$k.json now 16384 2>&1 \
        | grep -v "import warp\|mujoco_warp" | cut -c1-300
      k=$((k + 1))
    done
    tar czf "$OUT/flags.tgz" -C /tmp flags
    ;;
  final)  # Fig. 3 cold and warm (tail_chunk 2048), warm without the tail, then the benchmark
    export MJXWALK_CACHE=/tmp/xla7
    sweep fig3_cold sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 $FAST
    sweep fig3_warm sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 $FAST
    [ -n "${SHORT:-}" ] && exit 0  # SHORT=1: the two Fig. 3 runs only
    sweep fig3_notail sweeps/fig3.toml 100 chunk=16384 tail_chunk=0 $FAST
    BATCHES=16384,65536,131072,262144 BASELINE_S=5 bash "$0" "$OUT" bench
    ;;
  bench)
    timeout 280 python3 -m mjxwalk.cli bench --solver iterations=2,ls_iterations=4 \
      --batches ${BATCHES:-1024,4096,16384,65536,131072,262144} --baseline-seconds ${BASELINE_S:-10} \
      --json "$OUT/bench.json" --plot "$OUT/bench.png" 2>&1 | grep -v "import warp\|mujoco_warp"
    ;;
esac
