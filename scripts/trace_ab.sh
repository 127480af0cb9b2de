#!/usr/bin/env bash
# The traced programs kept on disk (mjxwalk/aot.py) against tracing anew, side by side in one
# shell (README, "Speed", session 7): the tiny sweep at the fast protocol, cold (an empty
# MJXWALK_CACHE) twice each, then warm (one shared cache, warmed by each mode once) three times
# each, alternating. "notraces" patches cli.trace_folder to None (the sweep as before). Prints a
# JSON line per run. Usage: bash scripts/trace_ab.sh [CONFIG [KEY=VALUE ...]], the pairs replacing
# the default protocol overrides (fast protocol, CPU settle, tail_chunk 4); e.g. on a GPU:
# bash scripts/trace_ab.sh sweeps/fig3.toml solver_iterations=2 ls_iterations=4 converge_strikes=4 \
#   settle_device=cpu chunk=16384 tail_chunk=2048
set -u
CONFIG=${1:-sweeps/tiny.toml}
shift $(( $# > 0 ? 1 : 0 ))
PROTO=("$@")
[ ${#PROTO[@]} -eq 0 ] && PROTO=(solver_iterations=2 ls_iterations=4 settle_device=cpu tail_chunk=4)
PYPROTO=$(printf "'--protocol', '%s', " "${PROTO[@]}")
TMP=$(mktemp -d)
run() {  # MODE CACHE PHASE
  rm -rf "$TMP/out"
  MJXWALK_CACHE=$2 python -c "
import json, sys, time
t0 = time.perf_counter()
from mjxwalk import cli
if '$1' == 'notraces': cli.trace_folder = lambda: None
cli.main(['sweep', '$CONFIG', '--out', '$TMP/out', '--quiet', $PYPROTO])
t = json.load(open('$TMP/out/manifest.json'))['timings']
print(json.dumps(dict(mode='$1', phase='$3', command_s=round(time.perf_counter() - t0, 2),
                      **{k: round(t[k], 2) for k in ('settle_trace_s', 'advance_trace_s', 'precompile_s', 'settle_s', 'stream_s', 'total_s')})))
" 2>&1 | grep '"mode"'
}
for rep in 1 2; do for mode in notraces traces; do rm -rf "$TMP/cold"; run $mode "$TMP/cold" cold; done; done
run notraces "$TMP/warm" warmup; run traces "$TMP/warm" warmup
for rep in 1 2 3; do for mode in notraces traces; do run $mode "$TMP/warm" warm; done; done
rm -rf "$TMP"
