#!/usr/bin/env bash
# The calibration's GPU runs (docs/calibration.md), one stage per command so that each fits a
# 10-minute device call:
#   bash scripts/gpu_calibration.sh search DIR [ARGS]
#                                                mjxwalk calibrate $CONFIG (default
#                                                sweeps/calibrate.toml; 1,024 candidates; ARGS such
#                                                as --model FILE.xml go to it); DIR holding a
#                                                partial search resumes it
#   bash scripts/gpu_calibration.sh fig3 DIR     the default robot's Fig. 3 at paper resolution
#                                                (sweeps/fig3.toml, fast preset; resumable)
#   bash scripts/gpu_calibration.sh best DIR SEARCH
#                                                the best of the search in SEARCH (its MJCF) at the
#                                                paper's resolution (sweeps/fig3_paper_cpu.toml in
#                                                GPU-sized batches; resumable)
#   bash scripts/gpu_calibration.sh study DIR [MODEL]
#                                                sweeps/k0_alpha.toml on MODEL (default fitted, the
#                                                default robot; 192 gaits; resumable)
# Each stage's cost (device, seconds, cases) is in its search.json or manifest.json.
set -euo pipefail
stage=${1:?usage: bash scripts/gpu_calibration.sh search|fig3|best|study DIR}
out=${2:?usage: bash scripts/gpu_calibration.sh search|fig3|best|study DIR}
shift 2
export PYTHONUNBUFFERED=1
nvidia-smi --query-gpu=name,memory.total --format=csv,noheader 2>/dev/null || echo "no nvidia-smi"
resume=()
case $stage in
  search)
    [[ -f $out/candidates.csv ]] && resume=(--resume)
    mjxwalk calibrate "${CONFIG:-sweeps/calibrate.toml}" --out "$out" --chunk 9440 --quiet "${resume[@]}" "$@" ;;
  fig3)
    [[ -f $out/manifest.json ]] && resume=(--resume)
    mjxwalk sweep sweeps/fig3.toml --preset fast --out "$out" --quiet "${resume[@]}" "$@" ;;
  best)
    [[ -f $out/manifest.json ]] && resume=(--resume)
    mjxwalk sweep sweeps/fig3_paper_cpu.toml --model "${1:?usage: best DIR SEARCH}/biped_calibrated.xml" \
      --protocol chunk=8192 --protocol tail_chunk=0 --out "$out" --quiet "${resume[@]}" ;;
  study)
    [[ -f $out/study.json || -d $out/pushes ]] && resume=(--resume)
    mjxwalk study sweeps/k0_alpha.toml --model "${1:-fitted}" --out "$out" --quiet "${resume[@]}" ;;
  *) echo "unknown stage '$stage': search, fig3, best or study" >&2; exit 2 ;;
esac
