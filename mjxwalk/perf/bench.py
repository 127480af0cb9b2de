"""`mjxwalk bench`: throughput of the real sweep kernel against a MuJoCo C + numpy baseline.

Measures, in one run on the current device: (a) closed-loop env-steps/s of the sweep kernel
(`programs.advance`: controller + physics.step (MJX) + event bookkeeping, every slot pushed differently) at
each batch size, compile time apart; (b) the baseline a user would otherwise write: MuJoCo C
stepping the same model with the same controller maths in numpy, one process per CPU core;
(c) the ratio; (d) peak device memory per case where the device reports it.
"""

import time

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.base import host
from mjxwalk.core import biped, physics, rollout
from mjxwalk.engine import programs
from mjxwalk.perf import baseline
from mjxwalk.robot import gait


def kernel_setup(opts: dict = None, settle_s: float = 3.0, model=None):
  """(mx, ix, gait params (1,), programs.Snapshots (1, 1)) of the reset gait at phi_ref = 1.5.

  opts: solver overrides for biped.load_model (iterations, ls_iterations, solver, eulerdamp);
  model: a MuJoCo model to use instead of the shipped one (opts are applied to it)."""
  m = biped.load_model(**(opts or {})) if model is None else biped.apply_options(model, **(opts or {}))
  ix = biped.Index.of(m)
  p = gait.default_params()
  cs, qpos, qvel = gait.start(m, p)
  mx, dx = rollout.put(m, qpos, qvel)
  ok, snap_cs, snap_d, visited, ref, _ = gait.settle(
    mx,
    ix,
    p,
    cs,
    dx,
    jnp.array([1.5]),
    int(settle_s / m.opt.timestep),
    int(round(gait.SNAPSHOT_WINDOW_S / m.opt.timestep)),
  )
  if not (bool(ok) and bool(visited[0])):
    raise RuntimeError("the benchmark gait did not settle")
  add = lambda t: jax.tree.map(lambda a: a[None], t)
  return mx, ix, add(p), programs.Snapshots(cs=add(snap_cs), d=add(snap_d), ref=add(ref))


def kernel_inputs(setup, batch: int):
  """(mx, ix, gait params, slots) for `programs.advance` at a batch (rounded up to the devices),
  every slot pushed differently and none ever finishing."""
  mx, ix, gp, snaps = setup
  sh, repl, n_dev = programs.sharding()
  batch = int(np.ceil(batch / n_dev) * n_dev)
  put = lambda a: jax.device_put(jnp.asarray(a), sh)
  mx, gp, snaps = jax.device_put((mx, gp, snaps), repl)
  zeros = np.zeros(batch, np.int32)
  empty = programs.empty_slots(snaps, batch, put)
  forces = np.linspace(-10.0, 30.0, batch).astype(np.float32)  # every slot its own push
  slots = programs.refill(
    snaps,
    empty,
    put(np.ones(batch, bool)),
    put(np.arange(batch, dtype=np.int32)),
    put(zeros),
    put(zeros),
    put(forces),
    put(np.full(batch, 0.1, np.float32)),
    jnp.int32(2**30),
    jnp.int32(0),
  )  # no case finishes: every window runs the whole batch
  return mx, ix, gp, slots


def measure_kernel(
  setup,
  batch: int,
  window_steps: int = 1000,
  windows: int = 3,
  unroll: int = 1,
  linalg: str = "mjx",
  kernel_opt_level="default",
  loops: physics.Loops = physics.UNROLLED,
):
  """Env-steps/s of `programs.advance` over `windows` windows of a batch, after one compile window
  (unroll: physics steps per turn of the window's loop; linalg: physics.LINALG; kernel_opt_level:
  as a sweep's protocol.kernel_opt_level, programs.kernel_compiler_options; loops: physics.Loops, as
  a sweep's protocol.solver_loop and line_search)."""
  mx, ix, gp, slots = kernel_inputs(setup, batch)
  batch = slots.case.shape[0]
  t0 = time.perf_counter()
  options = programs.kernel_compiler_options(kernel_opt_level)
  kernel = programs.advance.lower(mx, ix, gp, slots, window_steps, unroll, linalg, loops).compile(dict(options) or None)
  slots = kernel(mx, gp, slots)
  jax.block_until_ready(slots.d.qpos)
  first = time.perf_counter() - t0
  times = []
  for _ in range(windows):
    t0 = time.perf_counter()
    slots = kernel(mx, gp, slots)
    jax.block_until_ready(slots.d.qpos)
    times.append(time.perf_counter() - t0)
  med = float(np.median(times))
  peak = None
  try:
    stats = jax.local_devices()[0].memory_stats() or {}
    peak = stats.get("peak_bytes_in_use")
  except Exception:
    pass
  fell = float(np.mean(np.asarray(slots.sm.fell)))
  return dict(
    batch=batch,
    compile_and_first_window_s=first,
    window_median_s=med,
    compile_s=max(first - med, 0.0),
    env_steps_per_s=batch * window_steps / med,
    peak_bytes=peak,
    peak_bytes_per_case=(peak / batch) if peak else None,
    fraction_fallen=fell,
  )


def parse_variant(text: str) -> dict:
  """A solver variant "iterations=2,ls_iterations=2,solver=cg,eulerdamp=0" ("default": none) as
  load_model keyword arguments; unknown names or bad values raise ValueError naming them."""
  text = text.strip()
  if text in ("", "default"):
    return {}
  out = {}
  for item in text.split(","):
    key, sep, val = item.partition("=")
    key = key.strip()
    if not sep or key not in ("iterations", "ls_iterations", "solver", "eulerdamp"):
      raise ValueError(
        f"variant item {item!r}: expected NAME=VALUE with NAME one of iterations, ls_iterations, solver, eulerdamp"
      )
    if key == "solver":
      if val not in biped.SOLVERS:
        raise ValueError(f"variant solver={val!r} is not allowed; allowed: {', '.join(biped.SOLVERS)}")
      out[key] = val
    elif key == "eulerdamp":
      if val not in ("0", "1"):
        raise ValueError(f"variant eulerdamp={val!r} is not allowed; allowed: 0, 1")
      out[key] = val == "1"
    else:
      if not val.isdigit() or int(val) < 1:
        raise ValueError(f"variant {key}={val!r} must be an integer >= 1")
      out[key] = int(val)
  return out


def variant_name(opts: dict) -> str:
  return ",".join(f"{k}={int(v) if isinstance(v, bool) else v}" for k, v in sorted(opts.items())) or "default"


def _print_row(r, label=""):
  print(
    f"  {label}batch {r['batch']:>8d}: {r['env_steps_per_s'] / 1e6:8.2f} M env-steps/s  (window "
    f"{r['window_median_s'] * 1e3:.0f} ms, compile {r['compile_s']:.1f} s"
    + (f", {r['peak_bytes_per_case'] / 1024:.1f} KiB/case" if r["peak_bytes_per_case"] else "")
    + ")",
    flush=True,
  )


def _publish(doc, emit):
  """The best batch and the ratio from the rows so far; then emit(doc), if given."""
  good = [r for r in doc["rows"] if "env_steps_per_s" in r]
  if good:
    best = max(good, key=lambda r: r["env_steps_per_s"])
    doc.update(best_env_steps_per_s=best["env_steps_per_s"], best_batch=best["batch"])
  if doc["baseline"] and doc["best_env_steps_per_s"]:
    doc["ratio"] = doc["best_env_steps_per_s"] / doc["baseline_steps_per_s"]
  if emit:
    emit(doc)


def _measured(setup, batch, window_steps, windows, **kernel) -> dict:
  """measure_kernel's row, or the error that stopped it (out of memory at the largest sizes)."""
  try:
    return measure_kernel(setup, batch, window_steps, windows, **kernel)
  except Exception as e:  # noqa: BLE001 (recorded in the row and printed)
    return dict(batch=batch, error=f"{type(e).__name__}: {str(e)[:200]}")


def run(
  batches,
  window_steps=1000,
  windows=3,
  baseline_seconds=10.0,
  procs=None,
  opts=None,
  variants=(),
  variant_batch=None,
  emit=None,
  linalg="auto",
  kernel_opt_level="auto",
  loops: physics.Loops = physics.UNROLLED,
):
  """The whole benchmark: the baseline, the kernel at each batch size, the ratio; then each solver
  variant (load_model overrides) at variant_batch (default: the best batch). linalg: the kernel's,
  as a sweep's protocol.linalg ("auto": what a sweep on this platform runs); loops: its solver's
  loops (physics.Loops; they count only at up to physics.UNROLL_MAX iterations). Returns the JSON
  document; emit(doc), if given, gets it after every measurement, so a run stopped part way (a
  time limit) keeps what it measured."""
  opts = opts or {}
  linalg = physics.resolve_linalg(linalg)
  physics.check_loops(loops)
  doc = dict(
    device=host.device_name(),
    solver=variant_name(opts),
    linalg=linalg,
    loops=physics.Loops(*loops)._asdict(),
    kernel_compiler_options=dict(programs.kernel_compiler_options(kernel_opt_level)),
    window_steps=window_steps,
    rows=[],
    best_env_steps_per_s=None,
    best_batch=None,
    variants=[],
    baseline=None,
    baseline_steps_per_s=None,
    ratio=None,
    versions=host.versions(),
  )

  publish = lambda: _publish(doc, emit)

  # The baseline first, on the CPU cores alone: nothing of the device's is held yet.
  if baseline_seconds > 0:
    base = baseline.measure_baseline(procs, baseline_seconds)
    doc.update(baseline=base, baseline_steps_per_s=base["steps_per_s"])
    print(
      f"  baseline: MuJoCo C (default solver) + numpy controller, {base['procs']} processes: "
      f"{base['steps_per_s'] / 1e6:.3f} M steps/s ({base['per_proc_steps_per_s'] / 1e3:.1f} k/s each)",
      flush=True,
    )
    publish()
  setup = kernel_setup(opts)
  kernel = dict(linalg=linalg, kernel_opt_level=kernel_opt_level, loops=loops)
  for b in batches:
    doc["rows"].append(_measured(setup, b, window_steps, windows, **kernel))
    if "error" in doc["rows"][-1]:
      print(f"  batch {b:>8d}: {doc['rows'][-1]['error']}", flush=True)
      break
    _print_row(doc["rows"][-1])
    publish()
  for v in variants:
    row = dict(_measured(kernel_setup(v), variant_batch or doc["best_batch"], window_steps, windows, **kernel))
    row["variant"] = variant_name(v)
    doc["variants"].append(row)
    if "error" in row:
      print(f"  [{row['variant']}] {row['error']}", flush=True)
    else:
      _print_row(row, f"[{row['variant']}] ")
    publish()
  publish()
  if doc["ratio"]:
    print(
      f"  best: {doc['best_env_steps_per_s'] / 1e6:.2f} M env-steps/s at batch {doc['best_batch']} = "
      f"{doc['ratio']:.1f} x the baseline, on {doc['device']}"
    )
  return doc


def plot(doc, path_png):
  """Throughput against batch size (log-log), the baseline as a line."""
  import matplotlib.pyplot as plt

  from mjxwalk import plots

  good = [r for r in doc["rows"] if "env_steps_per_s" in r]
  fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
  ax.loglog(
    [r["batch"] for r in good],
    [r["env_steps_per_s"] for r in good],
    "o-",
    label=f"mjxwalk sweep kernel (MJX), solver: {doc.get('solver') or 'default'}, linalg: {doc.get('linalg', 'mjx')}",
  )
  for i, v in enumerate(r for r in doc.get("variants", []) if "env_steps_per_s" in r):
    ax.plot([v["batch"]], [v["env_steps_per_s"]], "s", ms=6, color=plt.cm.tab10(i + 2), label=f"solver: {v['variant']}")
  if doc.get("baseline_steps_per_s"):
    ax.axhline(
      doc["baseline_steps_per_s"],
      color="tab:red",
      ls="--",
      label=f"MuJoCo C + numpy, {doc['baseline']['procs']} processes",
    )
  ax.set_xlabel("batch (cases in flight)")
  ax.set_ylabel("closed-loop env-steps / s")
  ax.set_title(f"Throughput on {doc['device']}")
  ax.grid(alpha=0.3, which="both")
  ax.legend(fontsize=8)
  plots.save(fig, path_png)
