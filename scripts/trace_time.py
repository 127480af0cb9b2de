"""How long the sweep's two big programs take to trace (Python only: no compile, no run), for a
config: the stream's kernel (advance) at CHUNK slots, then the settle (settle_gaits, every gait at
once), in the order a sweep traces them, REPEAT times in this process (JAX's caches cleared in
between).
Runs with whichever mjxwalk package is first on sys.path, so two revisions can be compared side
by side: PYTHONPATH=OTHER_CHECKOUT python scripts/trace_time.py CONFIG [CHUNK] [REPEAT].
LAYOUT=sweep lays the slots out as a sweep on this machine does (a mesh on the CPU). Prints one
JSON line."""
import json, os, sys, time
import jax
import mjxwalk
from mjxwalk import biped, spec, sweep

config = sys.argv[1]
chunk = int(sys.argv[2]) if len(sys.argv) > 2 else 256
repeat = int(sys.argv[3]) if len(sys.argv) > 3 else 2
sp = sweep.resolve_linalg(spec.load(config, dict(solver_iterations=2, ls_iterations=4)))
m = biped.load_model(**sp.solver_options())
ix = biped.Index.of(m)
gp, plist = sweep.gait_params(sp)
mx, args, steps = sweep.settle_inputs(sp, m, gp, plist)
snaps = sweep.snapshot_shapes(ix, *sweep.gait_shapes(m, plist), len(sp.phases))
slots = jax.eval_shape(lambda s: sweep._empty(s, chunk), snaps)
if os.environ.get("LAYOUT") == "sweep":  # the slots laid out as the sweep lays them out here (sweep._sharding)
  case_sh, repl, _ = sweep._sharding()
  slots = jax.tree.map(lambda a: jax.ShapeDtypeStruct(a.shape, a.dtype, sharding=case_sh if a.size else repl), slots)
win = int(round(sp.window_s / m.opt.timestep))
if hasattr(sweep, "solver_loops"):  # since session 16
  kernel_statics = dict(linalg=sp.linalg, loops=sweep.solver_loops(sp))
else:  # session 15's line_search, or before it neither
  kernel_statics = dict(linalg=sp.linalg, **({"line_search": sp.line_search} if hasattr(sp, "line_search") else {}))
rows = {"advance_trace_s": [], "settle_trace_s": []}
for _ in range(repeat):
  jax.clear_caches()
  t0 = time.perf_counter()
  sweep.advance.trace(args[0], ix, gp, slots, win, 1, **kernel_statics)
  t1 = time.perf_counter()
  sweep.settle_gaits.trace(args[0], ix, *args[1:], *steps)
  t2 = time.perf_counter()
  rows["advance_trace_s"].append(round(t1 - t0, 3))
  rows["settle_trace_s"].append(round(t2 - t1, 3))
print(json.dumps(dict(package=os.path.dirname(mjxwalk.__file__), config=config, chunk=chunk,
                      layout=os.environ.get("LAYOUT", "none"), **rows)))
