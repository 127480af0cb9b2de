# Sourced by scripts/gpu_run2.sh and gpu_run3.sh: the environment and the sweep helper they share.
# sweep NAME CONFIG TIMEOUT [KEY=VALUE ...]: runs one sweep into /tmp/runs/NAME (its output in
# /tmp/runs/NAME.log, the last TAIL lines printed), prints its timings and packs the folder (no
# chunks/) and the log into $OUT/NAME.tgz. LOG_COMPILES=1 logs XLA's compiles there.
export PYTHONUNBUFFERED=1 MJXWALK_CACHE=${MJXWALK_CACHE:-/tmp/xla}
FAST="solver_iterations=2 ls_iterations=4 converge_strikes=4 settle_device=cpu"
nvidia-smi --query-gpu=name,memory.total --format=csv,noheader
mkdir -p /tmp/runs
sweep() {
  local name=$1 config=$2 limit=$3; shift 3
  local args=(); for o in "$@"; do args+=(--protocol "$o"); done
  echo "== sweep $config -> $name ($*)"
  ( time JAX_LOG_COMPILES=${LOG_COMPILES:-0} timeout "$limit" python3 -m mjxwalk.cli sweep "$config" --out "/tmp/runs/$name" --quiet "${args[@]}" ) > "/tmp/runs/$name.log" 2>&1
  tail -n "${TAIL:-25}" "/tmp/runs/$name.log"
  python3 -c "import json; m = json.load(open('/tmp/runs/$name/manifest.json')); print(json.dumps(dict(m['timings'], status=m['status'], cases_converged=m.get('cases_converged'))))"
  [ -f "/tmp/runs/$name/results.csv" ] && gzip -f "/tmp/runs/$name/results.csv"
  tar czf "$OUT/$name.tgz" -C /tmp/runs --exclude chunks "$name" "$name.log"
}
