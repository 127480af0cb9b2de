#!/usr/bin/env bash
# Session 7's levers, for a GPU (README, "Speed", session 7: written, not yet run on a GPU).
# Usage: scripts/gpu_run5.sh OUT levers|fig3|ref|traces|fidelity|inline|short|stream|mesh|h100
# levers: scripts/kernel_levers.py s7 (MJX's factorizations or written out, TF32 or float32 dots)
#   at 16384, 65536 and 131072 slots, with the compiled kernel's custom calls and fusions counted.
# fig3: Fig. 3 (fast protocol, chunk 16384, tail 2048) cold and warm as shipped, then cold and warm
#   with linalg=inline, then warm-ish with matmul_precision=highest (its programs are new: cold).
# ref: the fidelity reference at float32 dots: Fig. 3 with MuJoCo's default solver, converged exit,
#   matmul_precision=highest (about 200 s on an H100), to compare the fast runs against
#   (`mjxwalk compare`); figures/fig3 was run with JAX's default (TF32) dots.
# traces: scripts/sweep_ab.py on Fig. 3, modes notraces,new (the traced programs kept on disk
#   against tracing anew), cold twice and warm three times.
# fidelity (session 8's first call): Fig. 3 cold and warm as shipped, with float32 dots, and ref.
# short (session 8, when little device time was left): fidelity without ref.
# inline (session 8's second call): Fig. 3 cold and warm with linalg=inline.
# stream (session 9): scripts/sweep_ab.py on Fig. 3, modes new,order,rule,old (the queue's order and the converged exit's
#   shifted-gait rule, each patched out), then Fig. 3 at the fast settings with the full 30-strike
#   count, to check the rule against (`mjxwalk compare fig3_fast_full fig3_warm`).
# h100 (session 12, the first H100 with the factorizations written out and the plain layout):
#   Fig. 3 cold and warm as shipped, `mjxwalk bench` (2 iterations / 4 line-search, 1-131 k slots,
#   the default solver and 1 iteration at 65,536, the 16-core baseline), Fig. 3 at chunk 32768,
#   with float32 dots, then kernel_levers.py inline (MJX's factorizations beside written out).
# mesh (session 10): scripts/sweep_ab.py on Fig. 3, modes new,single, no caches: one device on a mesh (the
#   kernel traces MJX's step again) against the plain single-device layout (it reuses the settle's).
set -u
OUT=${1:?usage: scripts/gpu_run5.sh OUT levers|fig3|ref|traces|fidelity|inline|short|stream|mesh|h100}
MODE=${2:?usage: scripts/gpu_run5.sh OUT levers|fig3|ref|traces|fidelity|inline|short|stream|mesh|h100}
source "$(dirname "$0")/gpu_common.sh"
TAIL=4
export MJXWALK_CACHE=/tmp/xla8
case $MODE in
  levers)
    timeout 420 python3 scripts/kernel_levers.py "$OUT/levers.json" s7 16384 65536 131072 2>&1 \
      | grep -v "import warp\|mujoco_warp" | cut -c1-600
    ;;
  fig3)
    sweep fig3_cold sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 $FAST
    sweep fig3_warm sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 $FAST
    sweep fig3_inline_cold sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 linalg=inline $FAST
    sweep fig3_inline_warm sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 linalg=inline $FAST
    sweep fig3_f32dots sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 matmul_precision=highest $FAST
    ;;
  traces)
    timeout 560 python3 scripts/sweep_ab.py sweeps/fig3.toml notraces,new --cold 2 --warm 3 --shared chunk=16384 tail_chunk=2048 $FAST | tee "$OUT/trace_ab.jsonl"
    ;;
  fidelity|short)
    sweep fig3_cold sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 $FAST
    sweep fig3_warm sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 $FAST
    sweep fig3_f32dots sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 matmul_precision=highest $FAST
    [ "$MODE" = short ] || sweep fig3_ref_f32dots sweeps/fig3.toml 330 chunk=65536 converge_strikes=4 matmul_precision=highest
    ;;
  inline)
    sweep fig3_inline_cold sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 linalg=inline $FAST
    sweep fig3_inline_warm sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 linalg=inline $FAST
    ;;
  stream)
    timeout 380 python3 scripts/sweep_ab.py sweeps/fig3.toml new,order,rule,old --warm 1 chunk=16384 tail_chunk=2048 $FAST | tee "$OUT/stream_ab.jsonl"
    sweep fig3_fast_full sweeps/fig3.toml 150 chunk=16384 tail_chunk=2048 solver_iterations=2 ls_iterations=4 settle_device=cpu
    ;;
  h100)
    sweep fig3_cold sweeps/fig3.toml 120 chunk=16384 tail_chunk=2048 $FAST
    sweep fig3_warm sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 $FAST
    timeout 260 python3 -m mjxwalk.cli bench --batches 1024,4096,16384,65536,131072 \
      --solver iterations=2,ls_iterations=4 --variants "default;iterations=1,ls_iterations=1" \
      --variant-batch 65536 --json "$OUT/bench_h100.json" --plot "$OUT/bench_h100.png" 2>&1 \
      | grep -v "import warp\|mujoco_warp" | cut -c1-400
    sweep fig3_c32k sweeps/fig3.toml 100 chunk=32768 tail_chunk=2048 $FAST
    sweep fig3_f32dots sweeps/fig3.toml 100 chunk=16384 tail_chunk=2048 matmul_precision=highest $FAST
    timeout 150 python3 scripts/kernel_levers.py "$OUT/levers.json" inline 65536 131072 2>&1 \
      | grep -v "import warp\|mujoco_warp" | cut -c1-600
    ;;
  mesh)
    timeout 420 python3 scripts/sweep_ab.py sweeps/fig3.toml new,single --off 2 chunk=16384 tail_chunk=2048 $FAST | tee "$OUT/mesh_ab.jsonl"
    ;;
  ref)
    sweep fig3_ref_f32dots sweeps/fig3.toml 400 chunk=65536 converge_strikes=4 matmul_precision=highest
    ;;
esac
