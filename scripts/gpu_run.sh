#!/usr/bin/env bash
# The GPU runs behind figures/fig3/ and figures/bench/h100.json, in one device call (see README, "Speed").
# Usage: scripts/gpu_run.sh OUT   (OUT gets at most 8 files: logs, manifests, summaries, results)
set -u
OUT=${1:?usage: scripts/gpu_run.sh OUT}
export PYTHONUNBUFFERED=1 MJXWALK_CACHE=${MJXWALK_CACHE:-/tmp/xla}
nvidia-smi --query-gpu=name,memory.total --format=csv,noheader
sweep() {  # name, timeout, protocol overrides...
  local name=$1 limit=$2; shift 2
  local args=(); for o in "$@"; do args+=(--protocol "$o"); done
  echo "== sweep fig3 -> $name ($*)"
  ( time timeout "$limit" python3 -m mjxwalk.cli sweep ${SWEEP:-sweeps/fig3.toml} --out "$OUT/$name" "${args[@]}" ) 2>&1 | tr '\r' '\n' | grep -v '^\s*\[' | tail -n 25
  if [ ! -f "$OUT/$name/results.csv" ] && [ -d "$OUT/$name/chunks" ]; then  # unfinished: keep its parts
    tar czf "$OUT/$name/chunks.tgz" -C "$OUT/$name" chunks; fi
  rm -rf "$OUT/$name/chunks" "$OUT/$name/summary.md" "$OUT/$name/tolerance.csv"
}
sweep fig3 240 chunk=16384
sweep fig3_it2 140 chunk=16384 solver_iterations=2 ls_iterations=4
echo "== bench"
timeout 200 python3 -m mjxwalk.cli bench --batches ${BATCHES:-1024,8192,32768,131072} --windows 2 --window-steps ${WSTEPS:-500} \
  --baseline-seconds ${BASE_S:-8} --variants "iterations=2,ls_iterations=4;iterations=2,ls_iterations=2;iterations=1,ls_iterations=1" \
  --json "$OUT/bench.json" 2>&1
