#!/usr/bin/env bash
# Session 13's device calls. Usage: scripts/gpu_run6.sh OUT compile|ab|both|opt|final
# compile: scripts/compile_profile.py at 16,384 slots, each variant in a process of its own with no
#   cache: as shipped (XLA's own timers logged to $OUT/vlog_shipped.txt), the line search as MJX's
#   scan, and XLA's LLVM optimization level 1 and 0 (--xla_backend_optimization_level).
# ab: Fig. 3 cold, this checkout's sweep.py (the settle traced while the kernel compiles) against
#   68eb5d6's, two pairs and a warm run (scripts/ab_code.sh).
# opt (the second call): Fig. 3 cold as shipped (the kernel at LLVM level 1, the tail compiled after
#   the kernel), 68eb5d6's sweep.py, as shipped again, with kernel_opt_level=default, then warm;
#   then compile_profile.py at 16,384 and 65,536 slots at XLA's default level and at level 1.
# final (the third call): Fig. 3 cold as shipped (no tail batch, the gaits' starts in the settle's
#   thread) against 68eb5d6's sweep.py with its tail of 2,048 slots, alternating, two pairs; then warm.
# ab, opt and final need .ab/sweep_68eb5d6.py (untracked; carried to the device), made by
#   mkdir -p .ab && git show 68eb5d6:mjxwalk/sweep.py > .ab/sweep_68eb5d6.py
set -u
OUT=${1:?usage: scripts/gpu_run6.sh OUT compile|ab|both|opt|final}
MODE=${2:?usage: scripts/gpu_run6.sh OUT compile|ab|both|opt|final}
prof() {  # VARIANT XLA_FLAGS [BATCH]
  echo "== compile_profile $1 XLA_FLAGS='$2'"
  XLA_FLAGS="$2" MJXWALK_CACHE=off timeout 120 python3 scripts/compile_profile.py "$OUT/compile.json" "$1" "${3:-16384}" \
    2> "$OUT/stderr_$1_${#2}.txt" | cut -c1-700
  tail -n 3 "$OUT/stderr_$1_${#2}.txt" | cut -c1-300
}
with_old() {  # TAIL: the sweep helper, F (the fast protocol), and /tmp/old: this package with 68eb5d6's sweep.py
  source scripts/gpu_common.sh
  export TAIL=$1
  F="solver_iterations=2 ls_iterations=4 converge_strikes=4 settle_device=cpu chunk=16384"
  rm -rf /tmp/old && mkdir -p /tmp/old && cp -r mjxwalk /tmp/old/ && cp .ab/sweep_68eb5d6.py /tmp/old/mjxwalk/sweep.py
  REPO=$PWD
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
  opt)
    with_old 2
    MJXWALK_CACHE=/tmp/xo_new0 sweep new0 sweeps/fig3.toml 100 $F
    (cd /tmp/old && MJXWALK_CACHE=/tmp/xo_old1 sweep old1 "$REPO/sweeps/fig3.toml" 100 $F)
    MJXWALK_CACHE=/tmp/xo_new1 sweep new1 sweeps/fig3.toml 100 $F
    MJXWALK_CACHE=/tmp/xo_def1 sweep def1 sweeps/fig3.toml 100 $F kernel_opt_level=default
    MJXWALK_CACHE=/tmp/xo_new1 sweep new1_warm sweeps/fig3.toml 100 $F
    for b in 16384 65536; do
      prof shipped "" $b; prof shipped "--xla_backend_optimization_level=1" $b
    done
    rm -f "$OUT"/stderr_*
    ;;
  final)
    with_old 3
    MJXWALK_CACHE=/tmp/xf_n0 sweep n0 sweeps/fig3.toml 100 $F
    for i in 1 2; do
      (cd /tmp/old && MJXWALK_CACHE=/tmp/xf_o$i sweep o$i "$REPO/sweeps/fig3.toml" 100 $F tail_chunk=2048)
      MJXWALK_CACHE=/tmp/xf_n$i sweep n$i sweeps/fig3.toml 100 $F
    done
    MJXWALK_CACHE=/tmp/xf_n2 sweep n2_warm sweeps/fig3.toml 100 $F
    ;;
esac
