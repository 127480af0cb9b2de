"""Where the sweep kernel's cold time goes: its trace, XLA's compile, and a window's run, for one
variant of the kernel in this process (run each variant, and each XLA_FLAGS, in a process of its
own, with MJXWALK_CACHE=off so that nothing is loaded from a cache).

The kernel is `sweep.advance` as a Fig. 3 sweep runs it (2 iterations / 4 line-search, the
factorizations written out unless --linalg mjx, windows of 1,000 steps) at `batch` slots, from the
walk's start state (no settle: the kernel's arithmetic does not depend on the values).
Variants: shipped (both of the solver's loops unrolled); ls_scan (each line search as MJX's scan,
one copy of its body in the program instead of ls_iterations); loops_scan (the solver's iterations
kept as a loop too: physics.Loops("scan", "scan")).
Usage: MJXWALK_CACHE=off python scripts/compile_profile.py OUT.json shipped|ls_scan|loops_scan [batch] [--linalg=mjx|inline]
Prints one JSON line (trace_s, compile_s, window_s: the median of 3, env_steps_per_s, fusions,
xla_flags) and appends it to OUT.json's rows."""
import json, os, re, sys, time
import jax, jax.numpy as jnp, numpy as np
from mjxwalk import analysis, biped, cli, physics, rollout, sweep, walk

cli.use_compilation_cache()
args = [a for a in sys.argv[1:] if not a.startswith("--linalg")]
linalg = next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--linalg=")), physics.resolve_linalg("auto"))
out, variant = args[0], args[1]
batch = int(args[2]) if len(args) > 2 else 16384
VARIANTS = dict(shipped=physics.UNROLLED, ls_scan=physics.Loops("unrolled", "scan"), loops_scan=physics.Loops("scan", "scan"))
if variant not in VARIANTS:
  sys.exit(f"variant {variant!r} is not allowed; allowed: {', '.join(VARIANTS)}")

t_setup = time.perf_counter()
m = biped.load_model(iterations=2, ls_iterations=4)
ix = biped.Index.of(m)
p = walk.default_params()
cs, qpos, qvel = walk.start(m, p)
mx, d = rollout.put(m, qpos, qvel)
add = lambda t: jax.tree.map(lambda a: jnp.asarray(a)[None], t)
ref = jax.eval_shape(lambda c, x: rollout.strike_state(ix, c, x), cs, d)
snaps = sweep.Snapshots(cs=add(add(cs)), d=add(add(d)), ref=jnp.zeros((1, 2) + ref.shape, jnp.float32))
setup = (mx, ix, add(p), snaps)
from mjxwalk import bench  # noqa: E402 (kernel_inputs: every slot pushed differently, none finishing)
mx, ix, gp, slots = bench.kernel_inputs(setup, batch)
jax.block_until_ready(slots.d.qpos)
t0 = time.perf_counter()
lowered = sweep.advance.lower(mx, ix, gp, slots, 1000, 1, linalg, VARIANTS[variant])
t1 = time.perf_counter()
compiled = lowered.compile()
t2 = time.perf_counter()
times = []
for _ in range(4):
  tw = time.perf_counter()
  slots = compiled(mx, gp, slots)
  jax.block_until_ready(slots.d.qpos)
  times.append(time.perf_counter() - tw)
text = compiled.as_text()
med = float(np.median(times[1:]))
row = dict(variant=variant, linalg=linalg, batch=batch, device=sweep.device_name(),
           xla_flags=os.environ.get("XLA_FLAGS", ""), setup_s=t0 - t_setup, trace_s=t1 - t0, compile_s=t2 - t1,
           first_window_s=times[0], window_s=med, env_steps_per_s=batch * 1000 / med,
           fusions=len(re.findall(r"= \S+ fusion\(", text)), hlo_chars=len(text),
           custom_calls=len(re.findall(r"custom_call_target=", text)))
print(json.dumps(row), flush=True)
rows = json.load(open(out))["rows"] if os.path.exists(out) else []
analysis.write_json(out, dict(rows=rows + [row]))
