"""The sweep kernel's levers measured side by side in one process on one device (session 5):
the model with or without the sole-sole pair (MJX carries its rows at every step), MJX's solver
loop or physics.solve's unrolled one, and the window loop's scan unroll.
Usage: python scripts/kernel_levers.py OUT.json [batch ...] (default batches 16384 65536).
Prints one JSON line per measurement and writes them all to OUT.json after each."""
import json, re, sys
import jax, mujoco
from mujoco import mjx
from mjxwalk import analysis, bench, biped, cli, physics, sweep

cli.use_compilation_cache()
out, batches = sys.argv[1], [int(b) for b in sys.argv[2:]] or [16384, 65536]
xml = open(biped.model_path("biped.xml")).read()
with_pair = mujoco.MjModel.from_xml_string(re.sub(r"<contact>.*?</contact>", "", xml, flags=re.S))
opts = dict(iterations=2, ls_iterations=4)
unrolled = physics.step
variants = [("sole pair, MJX loop", with_pair, mjx.step, 1), ("no pair, MJX loop", None, mjx.step, 1),
            ("no pair, unrolled", None, unrolled, 1),
            ("no pair, unrolled, scan unroll 2", None, unrolled, 2)]
rows = []
for name, model, step, unroll in variants:
  physics.step = step  # rollout.physics_tick calls physics.step
  jax.clear_caches()
  setup = bench.kernel_setup(opts, model=model)
  for b in batches:
    r = dict(bench.measure_kernel(setup, b, 1000, 3, unroll), variant=name, device=sweep.device_name(), **opts)
    rows.append(r)
    print(json.dumps(r), flush=True)
    analysis.write_json(out, dict(rows=rows))
