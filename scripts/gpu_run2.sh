#!/usr/bin/env bash
# Session 4's GPU runs (README, "Speed"): the converged exit and the CPU settle on Fig. 3, the
# 1,000,000-case sweep, and the one-GPU point of the scaling run, in two device calls.
# Usage: scripts/gpu_run2.sh OUT fig3|fig3again|million|extra
# OUT gets one .tgz per sweep (manifest, summary, tolerance curves, results.csv.gz) and the log.
set -u
OUT=${1:?usage: scripts/gpu_run2.sh OUT fig3|million}
MODE=${2:?usage: scripts/gpu_run2.sh OUT fig3|fig3again|million|extra}
source "$(dirname "$0")/gpu_common.sh"
case $MODE in
  fig3)
    sweep fig3_conv_cold sweeps/fig3.toml 200 chunk=16384 $FAST          # empty XLA cache
    sweep fig3_conv_warm sweeps/fig3.toml 200 chunk=16384 $FAST          # the same again, cache warm
    sweep fig3_default_conv sweeps/fig3.toml 260 chunk=65536 converge_strikes=4  # default solver
    sweep fig3_it2 sweeps/fig3.toml 150 chunk=16384 solver_iterations=2 ls_iterations=4  # session 3's fast run, same card
    ;;
  million)
    sweep million_conv sweeps/million.toml 540 $FAST
    ;;
  fig3again)  # after the single-scan settle: the same two runs as fig3's first two
    sweep fig3_conv_cold sweeps/fig3.toml 150 chunk=16384 $FAST
    sweep fig3_conv_warm sweeps/fig3.toml 150 chunk=16384 $FAST
    ;;
  extra)
    for flags in "" "--xla_gpu_enable_command_buffer=FUSION,CUBLAS,CUBLASLT,CUSTOM_CALL,CUDNN,WHILE,CONDITIONAL --xla_gpu_graph_min_graph_size=1"; do
      XLA_FLAGS="$flags" timeout 120 python3 scripts/settle_time.py sweeps/fig3.toml settle_device=default solver_iterations=2 ls_iterations=4 2>&1 | tail -n 1
      echo "   XLA_FLAGS='$flags'"
    done
    timeout 100 python3 scripts/settle_time.py sweeps/fig3.toml settle_device=cpu solver_iterations=2 ls_iterations=4 2>&1 | tail -n 1
    sweep fig3_conv_w05 sweeps/fig3.toml 150 chunk=16384 window_s=0.5 $FAST
    timeout 300 python3 -m mjxwalk.cli scaling sweeps/fig3_fine.toml --devices 1 --out /tmp/runs/scaling \
      --json "$OUT/scaling.json" $(for o in $FAST; do echo --protocol $o; done) 2>&1 | tail -n 20
    ;;
esac
