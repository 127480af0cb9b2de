#!/usr/bin/env bash
# Fig. 3 cold (an empty MJXWALK_CACHE each run), this checkout's sweep.py against another revision's,
# alternating on one machine: the first run (this checkout's) warms the machine, then N pairs.
# Each run's folder and log go to $OUT/NAME.tgz (gpu_common.sh's sweep helper), timings printed.
# Session 12 ran it for the refill overlapped with the kernel's compile: scripts/ab_code.sh OUT c88ef10 2
# (from an untracked copy of c88ef10's sweep.py; the rest of the package is this checkout's).
# REV may be a file instead: that sweep.py (for a device whose git lacks the revision).
set -u
OUT=${1:?usage: scripts/ab_code.sh OUT REV [PAIRS]}
REV=${2:?usage: scripts/ab_code.sh OUT REV [PAIRS]}
PAIRS=${3:-2}
REPO=$PWD
source "$(dirname "$0")/gpu_common.sh"
export TAIL=2
F="solver_iterations=2 ls_iterations=4 converge_strikes=4 settle_device=cpu chunk=16384"
rm -rf /tmp/old && mkdir -p /tmp/old && cp -r mjxwalk /tmp/old/
if [ -f "$REV" ]; then cp "$REV" /tmp/old/mjxwalk/sweep.py; else git show "$REV:mjxwalk/sweep.py" > /tmp/old/mjxwalk/sweep.py; fi || exit 1
one() {  # NAME old|new: python -m runs the package of the folder it starts in
  export MJXWALK_CACHE=/tmp/xab_$1
  if [ "$2" = old ]; then (cd /tmp/old && sweep "$1" "$REPO/sweeps/fig3.toml" 100 $F); else sweep "$1" sweeps/fig3.toml 100 $F; fi
}
one new0 new
for i in $(seq 1 "$PAIRS"); do one old$i old; one new$i new; done
export MJXWALK_CACHE=/tmp/xab_new$PAIRS; sweep new${PAIRS}_warm sweeps/fig3.toml 100 $F
