"""Times the sweep's settle (each gait walked to steady state, batch = gaits) on the device that
protocol.settle_device names, run twice in one process (the second is the run without compile):
python scripts/settle_time.py CONFIG [protocol overrides KEY=VALUE ...], e.g. settle_device=cpu.
Prints one JSON line."""
import json, sys, time
import jax
from mjxwalk import biped, cli, spec, sweep
cli.use_compilation_cache()

config, over = sys.argv[1], sys.argv[2:]
sp = sweep.resolve_linalg(spec.load(config, dict(spec.protocol_override(o) for o in over)))
m = biped.load_model(**sp.solver_options())
ix = biped.Index.of(m)
gp, plist = sweep.gait_params(sp)
_, args, steps = sweep.settle_inputs(sp, m, gp, plist)
times = []
for _ in range(2):
  t = time.perf_counter()
  jax.block_until_ready(sweep.settle_gaits(args[0], ix, *args[1:], *steps))
  times.append(time.perf_counter() - t)
print(json.dumps(dict(where=sp.settle_device, device=str(jax.tree.leaves(args)[0].devices()), gaits=len(plist),
                      steps=steps[0] + steps[1], first_s=times[0], second_s=times[1], ms_per_step=1e3 * times[1] / (steps[0] + steps[1]),
                      overrides=over)))
