"""The kernel with MJX's factorizations against them written out (protocol.linalg), side by side in
one process on the current device, alternating. Usage: python scripts/inline_ab.py OUT.json [BATCH [REPS]]
(defaults 65536, 2). Prints and writes one row per measurement."""
import json, sys
from mjxwalk import analysis, bench, cli, sweep

cli.use_compilation_cache()
out = sys.argv[1]
batch = int(sys.argv[2]) if len(sys.argv) > 2 else 65536
reps = int(sys.argv[3]) if len(sys.argv) > 3 else 2
setup = bench.kernel_setup(dict(iterations=2, ls_iterations=4))
rows = []
for rep in range(reps):
  for linalg in ("mjx", "inline"):
    r = dict(bench.measure_kernel(setup, batch, 1000, 3, 1, linalg), linalg=linalg, rep=rep,
             device=sweep.device_name(), iterations=2, ls_iterations=4)
    rows.append(r)
    print(json.dumps(r), flush=True)
    analysis.write_json(out, dict(rows=rows))
