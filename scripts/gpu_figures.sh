#!/usr/bin/env bash
# The GPU folders of figures/ (figures/README.md), one stage per command so that each fits a
# 10-minute device call; every stage writes under OUTDIR and resumes a folder it finds there.
#   bash scripts/gpu_figures.sh fig3 OUTDIR     the default robot's Fig. 3 at the paper's resolution
#                                               (sweeps/fig3.toml, MuJoCo's default solver), then the
#                                               benchmark suite (scripts/gpu_bench.sh) against it
#   bash scripts/gpu_figures.sh million OUTDIR  sweeps/million.toml (fast preset) and its durations map
#   bash scripts/gpu_figures.sh study OUTDIR    the full K0 x alpha study (sweeps/k0_alpha.toml), fast preset
#   bash scripts/gpu_figures.sh calibration16 OUTDIR
#                                               the 16-axis calibration search at 128 x 8 candidates (a
#                                               generation's time is the bisection's sequential rounds, nearly
#                                               the same for 64 candidates or 128 on one GPU; a call that is
#                                               stopped leaves OUTDIR/calibration16_gpu to resume)
#   bash scripts/gpu_figures.sh profiles OUTDIR
#                                               the calibration loss's profiles along all 16 axes around the
#                                               default robot (5 values each, a 6 x 2 search per value; resumes)
#   bash scripts/gpu_figures.sh rabbit OUTDIR   the second robot, RABBIT (robots/rabbit/card.toml), at the paper's
#                                               phase resolution (sweeps/fig3_rabbit.toml), its Fig. 3 and map
#   bash scripts/gpu_figures.sh rabbit_study OUTDIR
#                                               the K0 x alpha study on RABBIT (sweeps/k0_alpha_rabbit.toml), fast preset
#   bash scripts/gpu_figures.sh biped7 OUTDIR   a leg of three joints (robots/biped7/card.toml): Fig. 3 at the
#                                               paper's phase resolution (sweeps/fig3.toml), its Fig. 3 and map
#   bash scripts/gpu_figures.sh biped7_study OUTDIR
#                                               the K0 x alpha study on biped7 (sweeps/k0_alpha.toml), fast preset
#   bash scripts/gpu_figures.sh rabbit_midswing OUTDIR
#                                               RABBIT's return map on the mid-stance section (docs/stability.md), as
#                                               figures/stability_midswing is made for the default robot (27 min on 2 CPU cores)
#   bash scripts/gpu_figures.sh best OUTDIR MODEL.xml
#                                               a robot (a search's best, written by mjxwalk robot model) at
#                                               the paper's resolution: sweeps/fig3.toml on it
# Each folder records its command, commit, card, date and wall time (provenance.json, manifest.json).
set -euo pipefail
stage=${1:?usage: bash scripts/gpu_figures.sh fig3|million|study|calibration16|profiles|rabbit|rabbit_study|rabbit_midswing|biped7|biped7_study|best OUTDIR [MODEL.xml]}
out=${2:?usage: bash scripts/gpu_figures.sh fig3|million|study|calibration16|profiles|rabbit|rabbit_study|rabbit_midswing|biped7|biped7_study|best OUTDIR [MODEL.xml]}
mkdir -p "$out"
export PYTHONUNBUFFERED=1
nvidia-smi --query-gpu=name,memory.total --format=csv,noheader 2>/dev/null || echo "no nvidia-smi"
resume() { [[ -f $1/manifest.json || -f $1/study.json || -d $1/pushes || -f $1/candidates.csv || -f $1/profile_rows.json ]] && echo --resume || true; }
case $stage in
  fig3)
    mjxwalk sweep run sweeps/fig3.toml --out "$out/fig3" --quiet $(resume "$out/fig3")
    mjxwalk figure fig3 "$out/fig3" && mjxwalk figure map "$out/fig3"
    bash scripts/gpu_bench.sh "$out/bench_gpu" "$out/fig3" ;;
  million)
    mjxwalk sweep run sweeps/million.toml --out "$out/million" --preset fast --quiet $(resume "$out/million")
    mjxwalk figure durations "$out/million" ;;
  study)
    # fast preset, 4096-case parts: with MuJoCo's default solver no part of 16,384 had finished after
    # 250 s on an H100 (192 gaits, some far off a steady walk); this way it took 198 s on an H200
    mjxwalk sweep study sweeps/k0_alpha.toml --out "$out/study_k0_alpha" --preset fast --protocol chunk=4096 --quiet \
      $(resume "$out/study_k0_alpha") ;;
  calibration16)
    mjxwalk calibrate run sweeps/calibrate16_cpu.toml --out "$out/calibration16_gpu" --population 128 --generations 8 \
      --chunk 8192 --no-sensitivity --slices 6 --quiet $(resume "$out/calibration16_gpu") ;;
  profiles)
    mjxwalk calibrate profile sweeps/calibrate16_cpu.toml --out "$out/calibration_profiles_gpu" --values 5 --population 6 \
      --generations 2 --chunk 8192 --quiet $(resume "$out/calibration_profiles_gpu") ;;
  rabbit)
    mjxwalk sweep run sweeps/fig3_rabbit.toml --robot robots/rabbit/card.toml --out "$out/fig3_rabbit" --quiet \
      $(resume "$out/fig3_rabbit")
    mjxwalk figure fig3 "$out/fig3_rabbit" && mjxwalk figure map "$out/fig3_rabbit" ;;
  rabbit_study)
    mjxwalk sweep study sweeps/k0_alpha_rabbit.toml --robot robots/rabbit/card.toml --out "$out/study_rabbit" --preset fast \
      --protocol chunk=4096 --quiet $(resume "$out/study_rabbit") ;;
  rabbit_midswing)
    mjxwalk cycle stability --robot robots/rabbit/card.toml --section midswing --condition both \
      --out "$out/stability_midswing_rabbit" --pairs 256 --settles 5 --repeats 8 --strides 12 ;;
  biped7)
    mjxwalk sweep run sweeps/fig3.toml --robot robots/biped7/card.toml --out "$out/fig3_biped7" --quiet \
      $(resume "$out/fig3_biped7")
    mjxwalk figure fig3 "$out/fig3_biped7" && mjxwalk figure map "$out/fig3_biped7" ;;
  biped7_study)
    mjxwalk sweep study sweeps/k0_alpha.toml --robot robots/biped7/card.toml --out "$out/study_biped7" --preset fast \
      --protocol chunk=4096 --quiet $(resume "$out/study_biped7") ;;
  best)
    model=${3:?usage: bash scripts/gpu_figures.sh best OUTDIR MODEL.xml}
    mjxwalk sweep run sweeps/fig3.toml --model "$model" --out "$out/best" --quiet $(resume "$out/best")
    mjxwalk figure fig3 "$out/best" && mjxwalk figure map "$out/best" ;;
  *) echo "unknown stage '$stage': fig3, million, study, calibration16, profiles, rabbit, rabbit_study, rabbit_midswing, biped7, biped7_study or best" >&2; exit 2 ;;
esac
