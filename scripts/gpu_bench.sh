#!/usr/bin/env bash
# The GPU benchmark suite (docs/performance.md): the sweep kernel's throughput against a MuJoCo C +
# numpy baseline, then the paper-resolution Fig. 3 with the fast preset, cold (empty caches) and
# warm (kept traces and compiled programs), each sweep's outcomes compared with REF (default
# figures/fig3: the same grid with MuJoCo's default solver).
# Usage: bash scripts/gpu_bench.sh OUTDIR [REF]   (writes bench.json, fig3_*.json, suite.json there)
set -euo pipefail
out=${1:?usage: bash scripts/gpu_bench.sh OUTDIR [REF]}
ref=${2:-figures/fig3}
mkdir -p "$out"
export PYTHONUNBUFFERED=1
work=$(mktemp -d)
export MJXWALK_CACHE="$work/cache"
nvidia-smi --query-gpu=name,memory.total --format=csv,noheader 2>/dev/null || echo "no nvidia-smi"

mjxwalk bench kernel --batches 4096,16384,32768 --baseline-seconds 10 --json "$out/bench.json" --plot "$out/bench.png"

run_fig3() {  # NAME: one Fig. 3 sweep with the fast preset; its manifest's timings and its agreement with figures/fig3
  local name=$1
  ( time mjxwalk sweep run sweeps/fig3.toml --out "$work/$name" --preset fast --quiet ) 2> "$work/$name.time"
  mjxwalk sweep compare "$ref" "$work/$name" --json "$out/${name}_compare.json" > /dev/null
  python3 - "$work/$name/manifest.json" "$work/$name.time" "$out/$name.json" <<'PY'
import json, re, sys
man = json.load(open(sys.argv[1]))
wall = re.search(r"real\s+(\d+)m([\d.]+)s", open(sys.argv[2]).read())
doc = dict(device=man["device"], git_revision=man["git_revision"], status=man["status"],
           command_s=int(wall.group(1)) * 60 + float(wall.group(2)) if wall else None,
           **{k: man["timings"].get(k) for k in ("total_s", "settle_s", "advance_compile_s", "stream_s", "env_steps_per_s")})
json.dump(doc, open(sys.argv[3], "w"), indent=1)
print(json.dumps(doc))
PY
}
run_fig3 fig3_cold
rm -rf "$work/fig3_cold"
run_fig3 fig3_warm
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
doc = {n: json.load(open(os.path.join(out, f"{n}.json"))) for n in ("fig3_cold", "fig3_warm")}
doc["fig3_same_outcome"] = {n: json.load(open(os.path.join(out, f"{n}_compare.json")))["same_outcome"] for n in ("fig3_cold", "fig3_warm")}
bench = json.load(open(os.path.join(out, "bench.json")))
doc["kernel_best_env_steps_per_s"] = max((r["env_steps_per_s"] for r in bench["rows"] if r.get("env_steps_per_s")), default=None)
json.dump(doc, open(os.path.join(out, "suite.json"), "w"), indent=1)
print(json.dumps(doc, indent=1))
PY
