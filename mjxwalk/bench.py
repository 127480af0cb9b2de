"""`mjxwalk bench`: throughput of the real sweep kernel against a MuJoCo C + numpy baseline.

Measures, in one run on the current device: (a) closed-loop env-steps/s of the sweep kernel
(`programs.advance`: controller + physics.step (MJX) + event bookkeeping, every slot pushed differently) at
each batch size, compile time apart; (b) the baseline a user would otherwise write: MuJoCo C
stepping the same model with the same controller maths in numpy, one process per CPU core;
(c) the ratio; (d) peak device memory per case where the device reports it.
"""

import multiprocessing as mp
import os
import time

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk import biped, gait, physics, programs, rollout, sweep
from mjxwalk import cpg as cpg_mod

# ----------------------------------------------------------------------------- the JAX kernel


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
    mx, ix, p, cs, dx, jnp.array([1.5]), int(settle_s / m.opt.timestep), 1300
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


# ----------------------------------------------------------------------------- the baseline


class NumpyController:
  """The controller maths of mjxwalk.controller (CPG, DMP, PD) in plain numpy, for the baseline.

  What a user without MJX would write for MuJoCo C. tests/test_bench.py pins it to the JAX
  controller_step, so the two cannot drift apart.
  """

  def __init__(self, p, cs):
    g = lambda a: np.asarray(a, np.float64)
    c, d = p.cpg, p.dmp
    self.K0, self.anneal, self.alpha, self.reset = float(c.K0), float(c.anneal), float(c.alpha), float(c.reset)
    self.kappa, self.kref, self.mu, self.r0, self.min_air = (
      float(c.kappa),
      float(c.kappa_ref),
      float(c.mu),
      g(c.r0),
      float(c.min_air),
    )
    self.C, self.w, self.c, self.h, self.ym = g(c.C), g(d.w), g(d.c), g(d.h), g(d.y_m)
    self.az, self.bz = float(d.alpha_z), float(d.beta_z)
    self.kp, self.kd, self.tmax, self.dt = g(p.kp), g(p.kd), g(p.tau_max), float(p.dt)
    s = cs.cpg
    self.phi_ref, self.om_hat, self.phi, self.om, self.r = (
      float(s.phi_ref),
      float(s.omega_hat),
      g(s.phi),
      g(s.omega),
      g(s.r),
    )
    self.n, self.t_strike, self.contact, self.t_off = 0, -np.inf, np.asarray(s.contact, bool), g(s.t_off)
    self.y, self.z = g(cs.dmp.y), g(cs.dmp.z)
    self.off = np.asarray(cpg_mod.LIMB_OFFSET, np.float64)
    self.strike_phase = np.asarray(cpg_mod.STRIKE_PHASE, np.float64)

  def step(self, t, q, dq, contact):
    """One tick: returns joint torques (4,)."""
    two_pi = 2 * np.pi
    psi = np.exp(-self.h * (np.mod(self.phi, two_pi)[:, None] - self.c) ** 2)
    v = np.stack([self.r * np.cos(self.phi), self.r * np.sin(self.phi)], 1)
    f = np.sum(psi * np.einsum("jnk,jk->jn", self.w, v), 1) / np.sum(psi, 1)
    dy = self.om * (self.z + f)
    q_des = self.y
    tau = np.clip(self.kp * (q_des - q) + self.kd * (dy - dq), -self.tmax, self.tmax)
    self.z = self.z + self.dt * self.om * self.az * (self.bz * (self.ym - self.y) - self.z)
    self.y = self.y + self.dt * dy
    strike = contact & ~self.contact & (t - self.t_off >= self.min_air)
    phi_ref_old = self.phi_ref
    om_hat_old = self.om_hat
    if strike.any():
      leg = 0 if strike[0] else 1
      self.n += 1
      if self.n > 1:
        gain = self.K0 / max(self.n - 1, 1) ** self.anneal
        self.om_hat = om_hat_old + gain * (np.pi / (t - self.t_strike) - om_hat_old)
      self.t_strike = t
      self.om = np.full(4, self.om_hat)
    om_limb = self.om
    if strike.any() and self.reset > 0.5:
      self.phi_ref = np.mod(self.strike_phase[leg] + self.alpha, two_pi)
    else:
      self.phi_ref = np.mod(phi_ref_old + om_hat_old * self.dt, two_pi)
    diff = self.phi[None, :] - self.phi[:, None]
    dphi = (
      om_limb + self.kappa * np.sum(self.C * np.sin(diff), 1) + self.kref * np.sin(phi_ref_old + self.off - self.phi)
    )
    self.r = self.r + self.dt * om_limb * self.mu * (self.r0 - self.r)
    self.phi = np.mod(self.phi + self.dt * dphi, two_pi)
    self.t_off = np.where(~contact & self.contact, t, self.t_off)
    self.contact = contact
    return tau


def _baseline_worker(args):
  seconds, opts = args
  import mujoco

  m = biped.load_model(**opts)
  ix = biped.Index.of(m)
  p = gait.default_params()
  cs, qpos, qvel = gait.start(m, p)
  d = mujoco.MjData(m)
  d.qpos[:], d.qvel[:] = qpos, qvel
  ctl = NumpyController(p, cs)
  q_i, dq_i, touch, gear = list(ix.q), list(ix.dq), list(ix.touch), np.array(ix.gear)
  steps, t0 = 0, time.perf_counter()
  while time.perf_counter() - t0 < seconds:
    for _ in range(1000):
      tau = ctl.step(d.time, d.qpos[q_i], d.qvel[dq_i], d.sensordata[touch] > 0)
      d.ctrl[:] = tau / gear
      mujoco.mj_step(m, d)
    steps += 1000
  return steps, time.perf_counter() - t0, float(d.qpos[ix.root_x])


def measure_baseline(procs: int = None, seconds: float = 10.0, opts: dict = None):
  """Total MuJoCo C + numpy steps/s over `procs` processes (default: one per CPU core)."""
  procs = procs or len(os.sched_getaffinity(0))
  ctx = mp.get_context("spawn")
  # The workers' JAX (the controller's parameters are jnp arrays) stays on the CPU: on a GPU host
  # each worker would otherwise try to take the GPU that this process holds (out of memory).
  saved = os.environ.get("JAX_PLATFORMS")
  os.environ["JAX_PLATFORMS"] = "cpu"
  try:
    with ctx.Pool(procs) as pool:
      out = pool.map(_baseline_worker, [(seconds, opts or {})] * procs)
  finally:
    if saved is None:
      del os.environ["JAX_PLATFORMS"]
    else:
      os.environ["JAX_PLATFORMS"] = saved
  return dict(
    procs=procs,
    steps_per_s=float(sum(s / w for s, w, _ in out)),
    per_proc_steps_per_s=float(np.median([s / w for s, w, _ in out])),
    walked_m=float(np.median([x for _, _, x in out])),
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
    device=sweep.device_name(),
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
    versions=sweep.versions(),
  )

  def publish():
    good = [r for r in doc["rows"] if "env_steps_per_s" in r]
    if good:
      best = max(good, key=lambda r: r["env_steps_per_s"])
      doc.update(best_env_steps_per_s=best["env_steps_per_s"], best_batch=best["batch"])
    if doc["baseline"] and doc["best_env_steps_per_s"]:
      doc["ratio"] = doc["best_env_steps_per_s"] / doc["baseline_steps_per_s"]
    if emit:
      emit(doc)

  # The baseline first, on the CPU cores alone: nothing of the device's is held yet.
  if baseline_seconds > 0:
    base = measure_baseline(procs, baseline_seconds)
    doc.update(baseline=base, baseline_steps_per_s=base["steps_per_s"])
    print(
      f"  baseline: MuJoCo C (default solver) + numpy controller, {base['procs']} processes: "
      f"{base['steps_per_s'] / 1e6:.3f} M steps/s ({base['per_proc_steps_per_s'] / 1e3:.1f} k/s each)",
      flush=True,
    )
    publish()
  setup = kernel_setup(opts)
  for b in batches:
    try:
      doc["rows"].append(
        measure_kernel(setup, b, window_steps, windows, linalg=linalg, kernel_opt_level=kernel_opt_level, loops=loops)
      )
    except Exception as e:  # out of memory at the largest sizes: record and stop
      doc["rows"].append(dict(batch=b, error=f"{type(e).__name__}: {str(e)[:200]}"))
      print(f"  batch {b:>8d}: {doc['rows'][-1]['error']}", flush=True)
      break
    _print_row(doc["rows"][-1])
    publish()
  for v in variants:
    batch = variant_batch or doc["best_batch"]
    try:
      row = measure_kernel(
        kernel_setup(v), batch, window_steps, windows, linalg=linalg, kernel_opt_level=kernel_opt_level, loops=loops
      )
    except Exception as e:
      row = dict(batch=batch, error=f"{type(e).__name__}: {str(e)[:200]}")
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
