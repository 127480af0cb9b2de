#!/usr/bin/env bash
# Session 13's device calls. Usage: scripts/gpu_run6.sh OUT compile|ab
# compile: scripts/compile_profile.py at 16,384 slots, each variant in a process of its own with no
#   cache: as shipped (XLA's own timers logged to $OUT/vlog_shipped.txt), the line search as MJX's
#   scan, and XLA's LLVM optimization level 1 and 0 (--xla_backend_optimization_level).
# ab: Fig. 3 cold, this checkout's sweep.py (the settle traced while the kernel compiles) against
#   68eb5d6's, two pairs and a warm run (scripts/ab_code.sh).
set -u
OUT=${1:?usage: scripts/gpu_run6.sh OUT compile|ab}
MODE=${2:?usage: scripts/gpu_run6.sh OUT compile|ab}
prof() {  # VARIANT XLA_FLAGS [extra env]
  echo "== compile_profile $1 XLA_FLAGS='$2'"
  XLA_FLAGS="$2" MJXWALK_CACHE=off timeout 120 python3 scripts/compile_profile.py "$OUT/compile.json" "$1" 16384 \
    2> "$OUT/stderr_$1_${#2}.txt" | cut -c1-700
  tail -n 3 "$OUT/stderr_$1_${#2}.txt" | cut -c1-300
}
case $MODE in
  compile|both)
    nvidia-smi --query-gpu=name,memory.total --format=csv,noheader
    ( export TF_CPP_MIN_LOG_LEVEL=0 TF_CPP_VMODULE=gpu_compiler=1,nvptx_compiler=1,compile_module_to_llvm_ir=1
      prof shipped "" )
    grep -a -i "took\|timer\|RunBackend\|RunHloPasses\|ptx\|llvm" "$OUT/stderr_shipped_0.txt" | cut -c1-250 | tail -n 40 > "$OUT/vlog_shipped.txt"
    head -c 300000 "$OUT/stderr_shipped_0.txt" > "$OUT/stderr_shipped_head.txt"; rm -f "$OUT/stderr_shipped_0.txt"
    cat "$OUT/vlog_shipped.txt"
    prof ls_scan ""
    prof shipped "--xla_backend_optimization_level=1"
    prof shipped "--xla_backend_optimization_level=0"
    ;;&
  ab|both)
    bash scripts/ab_code.sh "$OUT" .ab/sweep_68eb5d6.py 2  # 68eb5d6:mjxwalk/sweep.py, carried
    ;;
esac
