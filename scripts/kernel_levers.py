"""The sweep kernel's levers measured side by side in one process on one device.

Set s5 (session 5): the model with or without the sole-sole pair (MJX carries its rows at every
step), MJX's solver loop or physics.solve's unrolled one, and the window loop's scan unroll.
Set s6 (session 6): physics.solve's line search as MJX's scan or unrolled, and the scan unroll.
Set s7 (session 7): the step's small factorizations as MJX's cho_factor / cho_solve (library calls
on a GPU) or written out (physics.cho_factor / cho_solve, fused), each with JAX's default matmul
precision (TF32 on an H100/H200) or float32 dots (jax_default_matmul_precision "highest"); each
row also counts the compiled kernel's custom calls and fusions (`ops`).
Set inline: s7's first two rows (the factorizations, TF32 dots), a short device call.
Set rows (session 11): fewer constraint rows or another solver, each a model variant: the knees'
end stops off (8 rows instead of 10; the arithmetic differs only where a knee passes its range),
elliptic friction cones (3 rows a contact instead of 4; another friction model), the CG solver.
Set rows_inline: the shipped model, CG and the knees' stops off, each written out.
Set now: the shipped kernel alone (to compare XLA_FLAGS, which each row records, across processes).
Usage: python scripts/kernel_levers.py OUT.json s5|s6|s7|inline|rows|rows_inline|now [batch ...] (default batches 16384 65536).
Prints one JSON line per measurement and writes them all to OUT.json after each."""
import collections, contextlib, json, os, re, sys
import jax, mujoco
from mujoco import mjx
from mjxwalk import analysis, bench, biped, cli, physics, sweep

cli.use_compilation_cache()
out, which, batches = sys.argv[1], sys.argv[2], [int(b) for b in sys.argv[3:]] or [16384, 65536]
xml = open(biped.model_path("biped.xml")).read()
with_pair = lambda: mujoco.MjModel.from_xml_string(re.sub(r"<contact>.*?</contact>", "", xml, flags=re.S))
no_knee_limits = lambda: mujoco.MjModel.from_xml_string(
    re.sub(r'(name="[lr]knee" type="hinge"[^/]*?) range="[^"]*"', r"\1", xml))
elliptic = lambda: mujoco.MjModel.from_xml_string(xml.replace("<option ", '<option cone="elliptic" '))
cg = lambda: biped.apply_options(mujoco.MjModel.from_xml_string(xml), solver="cg")
unrolled, ls_unrolled = physics.step, physics._line_search_unrolled
# (name, model (None: the shipped one), physics.step, line search unrolled?, scan unroll[, linalg,
#  matmul precision])
SETS = dict(
    s5=[("sole pair, MJX loop", with_pair, mjx.step, True, 1), ("no pair, MJX loop", None, mjx.step, True, 1),
        ("no pair, unrolled", None, unrolled, False, 1), ("no pair, unrolled, scan unroll 2", None, unrolled, False, 2)],
    s6=[("line search as MJX's scan (session 5)", None, unrolled, False, 1),
        ("line search unrolled", None, unrolled, True, 1),
        ("line search unrolled, scan unroll 2", None, unrolled, True, 2)],
    s7=[("MJX's factorizations (session 6)", None, unrolled, True, 1, "mjx", None),
        ("factorizations written out", None, unrolled, True, 1, "inline", None),
        ("written out, float32 dots", None, unrolled, True, 1, "inline", "highest"),
        ("MJX's factorizations, float32 dots", None, unrolled, True, 1, "mjx", "highest")],
    rows=[("shipped (10 rows)", None, unrolled, True, 1), ("knee limits off (8 rows)", no_knee_limits, unrolled, True, 1),
          ("elliptic cones (8 rows)", elliptic, unrolled, True, 1), ("CG solver", cg, unrolled, True, 1)],
    rows_inline=[("shipped, written out", None, unrolled, True, 1, "inline", None),
                 ("CG solver, written out", cg, unrolled, True, 1, "inline", None),
                 ("knee limits off, written out", no_knee_limits, unrolled, True, 1, "inline", None)],
    now=[("shipped", None, unrolled, True, 1)])
SETS["inline"] = SETS["s7"][:2]
ONLY = {"line search unrolled, scan unroll 2": {16384}}  # variants measured at these batches only (compile time)
opts = dict(iterations=2, ls_iterations=4)


def census(setup, batch, unroll, linalg):
  """Custom calls by target and fusions in the compiled kernel (from the persistent cache)."""
  text = sweep.advance.lower(*bench.kernel_inputs(setup, batch), 1000, unroll, linalg).compile().as_text()
  calls = collections.Counter(re.findall(r'custom_call_target="([^"]+)"', text))
  return dict(custom_calls=dict(calls), fusions=len(re.findall(r"= \S+ fusion\(", text)))


rows = []
for name, model, step, ls, unroll, *more in SETS[which]:
  linalg, precision = more or ("mjx", None)
  physics.step = step  # rollout.physics_tick calls physics.step
  physics._line_search_unrolled = ls_unrolled if ls else contextlib.nullcontext
  jax.config.update("jax_default_matmul_precision", precision)
  jax.clear_caches()
  setup = bench.kernel_setup(opts, model=model() if model else None)
  for i, b in enumerate([b for b in batches if b in ONLY.get(name, {b})]):
    r = dict(bench.measure_kernel(setup, b, 1000, 3, unroll, linalg), variant=name, device=sweep.device_name(),
             xla_flags=os.environ.get("XLA_FLAGS", ""), cache=os.environ.get("MJXWALK_CACHE", ""),
             linalg=linalg, matmul_precision=precision, **opts)
    if which in ("s7", "inline") and i == 0:
      r["ops"] = census(setup, b, unroll, linalg)
    rows.append(r)
    print(json.dumps(r), flush=True)
    analysis.write_json(out, dict(rows=rows))
