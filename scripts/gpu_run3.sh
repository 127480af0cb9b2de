#!/usr/bin/env bash
# Session 5's GPU runs (README, "Speed"): the kernel's levers side by side, then Fig. 3 with the
# fast protocol, cold and warm cache, with JAX's compile log.
# Usage: scripts/gpu_run3.sh OUT levers|old|all|final|more
# old: the same two Fig. 3 runs with session 4's code (git archive 2d4b178 mjxwalk sweeps into .old/).
# all: fig3 cold and warm, old, levers, in one call. final: fig3 cold and warm, the benchmark.
# more: the new code at 3 iterations and at chunk 32768, the benchmark at 2 iterations / 4 line-search.
set -u
OUT=${1:?usage: scripts/gpu_run3.sh OUT levers|old|all|final|more}
MODE=${2:?usage: scripts/gpu_run3.sh OUT levers|old|all|final|more}
source "$(dirname "$0")/gpu_common.sh"
LOG_COMPILES=1 TAIL=4  # the sweeps log their compiles (figures/fig3_h200/runs.json counts them)
case $MODE in
  levers)
    timeout 330 python3 scripts/kernel_levers.py "$OUT/levers.json" s5 16384 65536 2>&1 | grep -v "import warp\|mujoco_warp"
    sweep fig3_cold sweeps/fig3.toml 120 chunk=16384 $FAST
    sweep fig3_warm sweeps/fig3.toml 120 chunk=16384 $FAST
    ;;
  old)
    ( cd .old && export MJXWALK_CACHE=/tmp/xla_old && sweep fig3_old_cold sweeps/fig3.toml 120 chunk=16384 $FAST \
      && sweep fig3_old_warm sweeps/fig3.toml 120 chunk=16384 $FAST )
    ;;
  all)  # one call: the new code's Fig. 3 runs, session 4's on the same card, then the levers
    sweep fig3_cold sweeps/fig3.toml 120 chunk=16384 $FAST
    sweep fig3_warm sweeps/fig3.toml 120 chunk=16384 $FAST
    bash "$0" "$OUT" old
    timeout 230 python3 scripts/kernel_levers.py "$OUT/levers.json" s5 16384 65536 2>&1 | grep -v "import warp\|mujoco_warp"
    ;;
  final)  # the new code's Fig. 3 (cold, warm), then the benchmark at 2 iterations / 4 line-search
    sweep fig3_cold sweeps/fig3.toml 100 chunk=16384 $FAST
    sweep fig3_warm sweeps/fig3.toml 100 chunk=16384 $FAST
    timeout 200 python3 -m mjxwalk.cli bench --solver iterations=2,ls_iterations=4 --batches 65536,131072,262144 \
      --baseline-seconds 5 --json "$OUT/bench.json" --plot "$OUT/bench.png" 2>&1 | grep -v "import warp\|mujoco_warp"
    ;;
  more)
    sweep fig3_it3 sweeps/fig3.toml 120 chunk=16384 solver_iterations=3 ls_iterations=4 converge_strikes=4 settle_device=cpu
    sweep fig3_c32k sweeps/fig3.toml 120 chunk=32768 $FAST
    timeout 260 python3 -m mjxwalk.cli bench --solver iterations=2,ls_iterations=4 --batches 16384,65536,131072,262144 \
      --variants "iterations=1,ls_iterations=1;iterations=3,ls_iterations=4" --variant-batch 131072 \
      --baseline-seconds 10 --json "$OUT/bench.json" --plot "$OUT/bench.png" 2>&1 | grep -v "import warp\|mujoco_warp"
    ;;
esac
