#!/usr/bin/env bash
# Session 14's device call. Usage: scripts/gpu_run7.sh OUT
# Fig. 3 as shipped with the fast protocol: the machine's first sweep (cold), one more cold run
# (each with an empty MJXWALK_CACHE) and a warm one; then the same with protocol.dtype = float64,
# cold, once (what double precision costs on this card; its outcomes against float32's).
set -u
OUT=${1:?usage: scripts/gpu_run7.sh OUT}
source scripts/gpu_common.sh
export TAIL=3
F="solver_iterations=2 ls_iterations=4 converge_strikes=4 settle_device=cpu chunk=16384"
MJXWALK_CACHE=/tmp/x7_0 sweep n0 sweeps/fig3.toml 100 $F
MJXWALK_CACHE=/tmp/x7_1 sweep n1 sweeps/fig3.toml 100 $F
MJXWALK_CACHE=/tmp/x7_1 sweep n1_warm sweeps/fig3.toml 100 $F
MJXWALK_CACHE=/tmp/x7_64 sweep f64 sweeps/fig3.toml 240 $F dtype=float64
