#!/usr/bin/env bash
# The limit-cycle results (docs/stability.md):
#   bash scripts/stability_figures.sh OUTDIR [cpu|gpu] [PART ...]
# cpu: the committed sizes, run on 2 CPU cores (about 100 minutes); gpu: the sizes planned for one
# GPU (more difference pairs, repeats, phases and a longer search). PART: stability (return map,
# multipliers, measured decay), prc (phase response curves, GSN), basins, design (the searched
# resetting curve), map (the spectral radius over K0 x alpha beside figures/study_quick), midswing
# (the return map on the mid-stance section, about 30 minutes), midswing_dt (the same at a 0.25 ms step,
# smaller, about 60 minutes: a single walk's 80,000 sequential steps run slower on a GPU than on 2 CPU
# cores, so it stays a CPU part), ladder (with reset on the 10 mechanical directions, its ladder at 192
# repeats, about 30 minutes), full_ladder (the same on the full state, about 25 minutes), full_no_reset
# (without reset on the full state, about 25 minutes), gsn (the GSN against the tolerated push over 96
# gaits, about 20 minutes), cycle (the spectral radius and measured decay of gsn's walking gaits against
# their tolerance, about 25 minutes),
# trial (the designed resetting curve against the best alpha at equal budget, about 20 minutes; gpu: 3 seeds,
# 8 phases x 8 starts, 40 evaluations a search, into OUTDIR/reset_trial_gpu).
# No PART: all but midswing_dt, ladder, full_ladder and full_no_reset, in that order.
# OUTDIR/stability, OUTDIR/reset_design, OUTDIR/reset_trial(_gpu), OUTDIR/stability_map,
# OUTDIR/stability_midswing(_dt250us, _dt250us_ladder, _dt250us_full_ladder, _dt250us_full_no_reset),
# OUTDIR/gsn_map, OUTDIR/cycle_map.
set -euo pipefail
out=${1:?usage: bash scripts/stability_figures.sh OUTDIR [cpu|gpu] [PART ...]}
size=${2:-cpu}
shift $(( $# >= 2 ? 2 : 1 ))
parts=${*:-stability prc basins design map midswing gsn cycle trial}
mkdir -p "$out"
export PYTHONUNBUFFERED=1
if [ "$size" = gpu ]; then
  stab="--pairs 4096 --repeats 256 --strides 20 --settles 5"; prc="--phases 32 --forces=-3,-2,-1.5,-1,-0.5,0.5,1,2,4,6,8 --chunk 1024"
  basins="--n 41 --seconds 8 --chunk 2048"; design="--generations 24 --population 16 --chunk 4096"
  map="--K0 0,0.05,0.2 --alpha 0,0.4,0.8,1.2 --pairs 1024 --repeats 64 --strides 16"
  mid="--pairs 2048 --settles 5 --repeats 64 --strides 16"
  trial="--seeds 3 --phases 8 --starts 8 --generations 5 --population 8 --chunk 16384"; trial_out=reset_trial_gpu
else
  stab="--pairs 512 --sigmas 0.1,0.2 --repeats 32 --strides 12 --settles 5"; prc="--phases 16 --forces=-2,-1,-0.5,0.5,1,2,4,6"
  basins="--n 17 --seconds 6"; design="--generations 5 --population 8 --phases 4 --settle 8 --after 4"
  map="--K0 0,0.05,0.2 --alpha 0,0.4,0.8,1.2 --pairs 128 --repeats 16 --strides 8 --settle 12"
  mid="--pairs 256 --settles 5 --repeats 8 --strides 12"
  trial="--seeds 1 --phases 8 --starts 1 --generations 3 --population 4"; trial_out=reset_trial
fi
for part in $parts; do
  case $part in
    stability) mjxwalk cycle stability $stab --out "$out/stability" ;;
    prc) mjxwalk cycle prc $prc --out "$out/stability" ;;
    basins) mjxwalk cycle basins $basins --spans 0.5,5 --out "$out/stability" ;;
    design) mjxwalk reset design $design --quiet --out "$out/reset_design" ;;
    midswing) mjxwalk cycle stability --section midswing --condition both $mid --out "$out/stability_midswing" ;;
    gsn) mjxwalk cycle gsn --out "$out/gsn_map" ;;
    cycle) mjxwalk cycle gaits --gaits "$out/gsn_map" --quiet --out "$out/cycle_map" ;;
    ladder) mjxwalk cycle stability --section midswing --condition reset --timestep 0.00025 --pairs 128 --sigmas 0.05 \
      --settles 1 --repeats 192 --strides 6 --amplitudes 0.5,1,2 --out "$out/stability_midswing_dt250us_ladder" ;;
    full_no_reset) mjxwalk cycle stability --section midswing --condition no_reset --timestep 0.00025 --pairs 256 \
      --sigmas 0.1 --settles 1 --repeats 24 --strides 10 --amplitudes 0.5,1,2 --subspace full \
      --out "$out/stability_midswing_dt250us_full_no_reset" ;;
    full_ladder) mjxwalk cycle stability --section midswing --condition reset --timestep 0.00025 --pairs 256 --sigmas 0.05 \
      --settles 1 --repeats 192 --strides 6 --amplitudes 0.5,1,2 --subspace full --out "$out/stability_midswing_dt250us_full_ladder" ;;
    trial) mjxwalk reset trial $trial --resume --quiet --out "$out/$trial_out" ;;
    midswing_dt) mjxwalk cycle stability --section midswing --condition both --timestep 0.00025 --pairs 128 --settles 3 \
      --repeats 16 --strides 12 --sigmas 0.05,0.1,0.4 --amplitudes 0.5,1,2,4,6,8 --out "$out/stability_midswing_dt250us" ;;
    map) mjxwalk cycle map $map --study figures/study_quick --out "$out/stability_map" ;;
    *) echo "unknown part $part" >&2; exit 2 ;;
  esac
done
