#!/usr/bin/env bash
# The limit-cycle results at their committed size (docs/stability.md), on one GPU:
#   bash scripts/stability_figures.sh OUTDIR [PART ...]
# PART: stability (return map, multipliers, measured decay), prc (phase response curves, GSN),
# basins, design (the searched resetting curve and its Fig. 3 sweep), map (the spectral radius
# over K0 x alpha beside figures/study_quick). No PART: all of them, in that order.
set -uo pipefail
out=${1:?usage: bash scripts/stability_figures.sh OUTDIR [PART ...]}
shift
parts=${*:-stability prc basins design map}
mkdir -p "$out"
export PYTHONUNBUFFERED=1
for part in $parts; do
  case $part in
    stability) mjxwalk stability --pairs 4096 --repeats 256 --strides 20 --out "$out/stability" ;;
    prc) mjxwalk prc --phases 32 --forces=-6,-4,-3,-2,-1,1,2,4,8,12,16 --chunk 1024 --out "$out/stability" ;;
    basins) mjxwalk basins --n 41 --seconds 8 --spans 0.5,5 --chunk 2048 --out "$out/stability" ;;
    design)
      mjxwalk design-reset --generations 24 --population 16 --chunk 4096 --quiet --out "$out/reset_design"
      python3 - "$out/reset_design/design.json" "$out/reset_design/quick_designed.toml" <<'PY'
import json, sys, tomllib
best = json.load(open(sys.argv[1]))["best"]["params"]
base = open("sweeps/quick.toml").read()
doc = tomllib.loads(base)
lines = [l for l in base.splitlines() if not l.startswith("condition")]
lines = [l.replace('name = "quick"', 'name = "quick_designed"') for l in lines]
text = "\n".join(lines).replace("[grid]", '[grid]\ncondition = ["reset"]', 1)
text += "\n[params]\n" + "\n".join(f"{k} = [{v!r}]" for k, v in best.items()) + "\n"
open(sys.argv[2], "w").write(text)
PY
      mjxwalk sweep "$out/reset_design/quick_designed.toml" --out "$out/reset_design/quick" --quiet \
        && mjxwalk figure fig3 "$out/reset_design/quick" ;;
    map) mjxwalk stability-map --pairs 1024 --repeats 64 --strides 16 --study figures/study_quick --out "$out/stability_map" ;;
    *) echo "unknown part $part" >&2; exit 2 ;;
  esac
done
