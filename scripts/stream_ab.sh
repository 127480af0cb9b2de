#!/usr/bin/env bash
# Session 9's two stream changes against the stream before them, side by side in one shell
# (README, "Speed", session 9): the queue hardest push first (sweep.queue_order) and the converged
# exit taking a shifted, repeating gait (rollout.near_steady). Modes patch them out at trace time:
#   new: as shipped; order: the table's order, new rule; rule: hardest first, the band alone;
#   old: the table's order and the band alone (the stream of session 8).
# Each mode keeps its own MJXWALK_CACHE (the traced programs' key does not see the patches), is
# run once to warm it, then REPS more times, alternating. Prints a JSON line per run, with the
# stream's windows and seconds and the cases that walked all steps_after strikes.
# Usage: bash scripts/stream_ab.sh [CONFIG [REPS [KEY=VALUE ...]]], the pairs replacing the
# default protocol overrides (fast protocol, converged exit, CPU settle, tail 4); on a GPU:
# bash scripts/stream_ab.sh sweeps/fig3.toml 2 solver_iterations=2 ls_iterations=4 \
#   converge_strikes=4 settle_device=cpu chunk=16384 tail_chunk=2048
set -u
CONFIG=${1:-sweeps/tiny.toml}
REPS=${2:-2}
shift $(( $# > 2 ? 2 : $# ))
PROTO=("$@")
[ ${#PROTO[@]} -eq 0 ] && PROTO=(solver_iterations=2 ls_iterations=4 converge_strikes=4 settle_device=cpu tail_chunk=4)
PYPROTO=$(printf "'--protocol', '%s', " "${PROTO[@]}")
TMP=$(mktemp -d)
run() {  # MODE PHASE
  rm -rf "$TMP/out"
  MJXWALK_CACHE="$TMP/cache_$1" python3 -c "
import json, sys, time
t0 = time.perf_counter()
from mjxwalk import cli, rollout, sweep
if '$1' in ('order', 'old'): sweep.queue_order = lambda cases, pending: list(pending)
if '$1' in ('rule', 'old'): rollout.BAND_WIDE = 0.0  # near_steady: the band alone
cli.main(['sweep', '$CONFIG', '--out', '$TMP/out', '--quiet', $PYPROTO])
m = json.load(open('$TMP/out/manifest.json'))
t = m['timings']
res = sweep.read_results_csv('$TMP/out/results.csv')
full = int(((res['status'] == 'tolerated') & (res['steps_after'] >= m['spec']['steps_after'])).sum())
print(json.dumps(dict(mode='$1', phase='$2', command_s=round(time.perf_counter() - t0, 2), walked_all=full,
                      tail=[r[1] for r in t['window_log']['rows']][-6:],
                      **{k: round(t[k], 2) for k in ('total_s', 'stream_s', 'windows', 'busy_steps',
                                                     'slot_utilisation', 'effective_env_steps_per_s')})))
" 2>&1 | grep '"mode"'
}
for mode in new order rule old; do run $mode warmup; done
for rep in $(seq "$REPS"); do for mode in new order rule old; do run $mode warm; done; done
rm -rf "$TMP"
