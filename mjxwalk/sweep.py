"""The perturbation sweep engine (DESIGN.md, paper Sec. IV).

For each gait (condition x controller parameters) the robot walks once from the default start to
its steady gait; the full state (mjx.Data + controller state) is snapshotted when phi_ref first
crosses each target phase; every case (force, direction, duration at that phase) starts from its
snapshot. A fixed-size batch of slots, vmapped and sharded over all local devices, runs in time
windows; after each window the finished cases (fell, walked `steps_after` more steps, or, with
`converge_strikes`, back on the steady gait for that many heel strikes) leave and pending cases
take their slots (stream compaction), so a sweep costs the steps its cases need.
A case's outcome depends on nothing but its own inputs, so batch layout, device count and resuming
do not change results. The pure part (`settle`, `refill`, `advance`) knows no files; `run` is the
shell: every `chunk` finished cases written atomically, resumable, a progress line, a manifest.
"""

import collections
import contextlib
import dataclasses
import functools
import hashlib
import json
import os
import re
import subprocess
import sys
import threading
import time

import jax
import jax.numpy as jnp
import numpy as np
from jax.sharding import Mesh, NamedSharding, PartitionSpec, SingleDeviceSharding

from mujoco import mjx

from mjxwalk import aot, biped, controller, physics, rollout, spec as spec_mod, walk
from mjxwalk._pytree import pytree_dataclass
from mjxwalk.controller import ControllerParams, ControllerState

STATUS = ("tolerated", "fell", "diverged", "unvisited", "no_gait", "timeout")
TOLERATED, FELL, DIVERGED, UNVISITED, NO_GAIT, TIMEOUT = range(len(STATUS))
CHUNK_FIELDS = ("status", "steps", "fall_time", "fall_cause")
PART = "part_{:06d}.npz"  # one file per `chunk` finished cases
PART_OF = "part_p{:03d}_{:06d}.npz"  # the same, written by process p of several


# ----------------------------------------------------------------------------- pure core


def _tree_index(tree, *idx):
  return jax.tree.map(lambda a: a[idx], tree)


def _settle(m, ix, p: ControllerParams, cs, d, phases, settle_steps: int, window_steps: int, linalg: str,
            loops: physics.Loops, lift):
  """settle's loop for one gait (lift: the identity) or a batch of them (lift: jax.vmap, each
  array a (G,) batch): one scan whose body steps the batch (lift(...) inside the loop, so that
  the loop's trace is one pass: rollout.tick)."""
  n_p = phases.shape[0]
  stack = lambda x: jax.tree.map(lambda a: jnp.broadcast_to(a, (n_p,) + a.shape), x)

  def observe(p, cs, cs2, d2, obs):  # in the window: snapshots and the steady strike states
    snap_cs, snap_d, visited, ref = obs
    ref = jnp.where(rollout.counted_strike(cs, cs2), ref.at[cs2.cpg.last_leg].set(rollout.strike_state(ix, cs2, d2)), ref)
    prev, cur = cs.cpg.phi_ref, cs2.cpg.phi_ref
    delta = jnp.mod(cur - prev, 2 * jnp.pi)
    smooth = jnp.abs(delta - cs.cpg.omega_hat * p.dt) < 1e-3  # no reset jump on this tick
    hit = ~visited & smooth & (jnp.mod(phases - prev, 2 * jnp.pi) < delta) & (jnp.mod(phases - prev, 2 * jnp.pi) > 0)
    take = lambda new, old: jnp.where(hit.reshape((n_p,) + (1,) * (old.ndim - 1)), new, old)
    snap_cs = jax.tree.map(lambda o, n: take(jnp.broadcast_to(n, o.shape), o), snap_cs, cs2)
    snap_d = jax.tree.map(lambda o, n: take(jnp.broadcast_to(n, o.shape), o), snap_d, d2)
    return snap_cs, snap_d, visited | hit, ref

  def walk_on(p, cs, d, sm):
    (cs2, d2, sm), _ = rollout.tick(m, ix, p, rollout.no_push(), (cs, d, sm), linalg, loops)
    return cs2, d2, sm

  def tick(carry, k):  # one scan for the walk and the window: the physics is traced once
    cs, d, obs, sm = carry
    cs2, d2, sm = lift(walk_on)(p, cs, d, sm)
    obs = jax.lax.cond(k >= settle_steps, lambda o: lift(observe)(p, cs, cs2, d2, o), lambda o: o, obs)
    return (cs2, d2, obs, sm), None

  def start(cs, d):
    ss = rollout.strike_state(ix, cs, d)
    return (stack(cs), stack(d), jnp.zeros(n_p, bool), jnp.zeros((2,) + ss.shape, ss.dtype)), rollout.init_summary(8, d.time)

  obs, sm = lift(start)(cs, d)
  (_, _, (snap_cs, snap_d, visited, ref), sm), _ = jax.lax.scan(tick, (cs, d, obs, sm), jnp.arange(settle_steps + window_steps))
  return ~sm.fell, snap_cs, snap_d, visited, ref, sm


@functools.partial(jax.jit, static_argnames=("ix", "settle_steps", "window_steps", "linalg", "loops"))
def settle(m, ix, p: ControllerParams, cs, d, phases, settle_steps: int, window_steps: int, linalg: str = "mjx",
           loops: physics.Loops = physics.UNROLLED):
  """Walks one gait to steady state, then snapshots (cs, d) at each target phase (P,).

  Returns (ok, snap_cs, snap_d, visited (P,), ref (2, D), summary of the settling walk). A phase
  is visited when phi_ref advances continuously across it (not jumped over by a reset) in the
  window after settle_steps; ok is False when the robot fell before the window ended; ref is the
  steady gait's rollout.strike_state at the window's last left (0) and right (1) heel strike.
  """
  return _settle(m, ix, p, cs, d, phases, settle_steps, window_steps, linalg, loops, lambda f: f)


@functools.partial(jax.jit, static_argnames=("ix", "settle_steps", "window_steps", "linalg", "loops"))
def settle_gaits(m, ix, gp: ControllerParams, cs, d, phases, settle_steps: int, window_steps: int, linalg: str = "mjx",
                 loops: physics.Loops = physics.UNROLLED):
  """settle for every gait (G,) of gp, cs, d at once (each output with a leading (G,) axis)."""
  return _settle(m, ix, gp, cs, d, phases, settle_steps, window_steps, linalg, loops, jax.vmap)


@pytree_dataclass
class Slots:
  """The batch in flight: one case per slot (C,), each with its own state.

  case: index into the case table (-1: empty slot); windows: windows run so far."""

  case: jax.Array
  gait: jax.Array
  cs: ControllerState
  d: mjx.Data
  push: rollout.Push
  sm: rollout.Summary
  windows: jax.Array


@pytree_dataclass
class Snapshots:
  """Where cases start: each gait's state at each target phase, cs and d (G, P), and its steady
  gait's heel-strike states, ref (G, 2, D) (see settle)."""

  cs: ControllerState
  d: mjx.Data
  ref: jax.Array


@jax.jit
def refill(snaps: Snapshots, slots: Slots, take, case, gait, phase, force, duration, steps_after,
           converge_after) -> Slots:
  """Starts new cases in the slots where take (C,) is set, each from its (gait, phase) snapshot.

  The push of force (N, signed) for duration (s) starts at the snapshot's time. A case is done
  after steps_after heel strikes, or after converge_after (> 0) consecutive ones back on its
  gait's steady band (rollout.Summary).
  """
  cs = _tree_index(snaps.cs, gait, phase)
  d = _tree_index(snaps.d, gait, phase)
  sm = jax.vmap(lambda t0, ref: rollout.init_summary(1, t0, steps_after, ref, converge_after))(d.time, snaps.ref[gait])
  fresh = Slots(case=case, gait=gait, cs=cs, d=d, push=rollout.Push(force=force, t_start=d.time, duration=duration),
                sm=sm, windows=jnp.zeros_like(case))
  pick = lambda new, old: jnp.where(take.reshape(take.shape + (1,) * (old.ndim - 1)), new, old)
  return jax.tree.map(pick, fresh, slots)


@functools.partial(jax.jit, static_argnames=("ix", "window_steps", "unroll", "linalg", "loops"))
def advance(m, ix, gait_p: ControllerParams, slots: Slots, window_steps: int, unroll: int = 1,
            linalg: str = "mjx", loops: physics.Loops = physics.UNROLLED) -> Slots:
  """Runs every slot window_steps physics steps (a finished case's summary no longer changes);
  linalg: physics.LINALG; loops: physics.Loops."""
  p = _tree_index(gait_p, slots.gait)
  step = jax.vmap(lambda p, push, carry: rollout.tick(m, ix, p, push, carry, linalg, loops)[0])  # the batch inside the loop
  (cs, d, sm), _ = jax.lax.scan(lambda carry, _: (step(p, slots.push, carry), None), (slots.cs, slots.d, slots.sm),
                                None, length=window_steps, unroll=unroll)
  return slots.replace(cs=cs, d=d, sm=sm, windows=slots.windows + 1)


@jax.jit
def _harvest(slots: Slots, max_windows):
  """What the host loop reads after a window: (case, done, *outcome) per slot, in one program."""
  return (slots.case, slots.sm.done() | (slots.windows >= max_windows)) + tuple(outcome(slots.sm))


def outcome(sm: rollout.Summary):
  """(status, steps, fall time since the push, fall cause) of finished summaries."""
  status = jnp.where((sm.steps >= sm.stop_after) | sm.converged(), TOLERATED,
           jnp.where(sm.fall_cause == biped.FALL_DIVERGED, DIVERGED, jnp.where(sm.fell, FELL, TIMEOUT)))
  return status, sm.steps, sm.fall_time - sm.t0, sm.fall_cause


# ----------------------------------------------------------------------------- case table


def case_table(sp: spec_mod.SweepSpec):
  """All cases in a fixed order (gait, phase, duration, direction, force): dict of (N,) arrays."""
  rows = dict(gait=[], phase=[], duration=[], direction=[], force=[])
  for g in range(len(sp.gaits())):
    for pi in range(len(sp.phases)):
      for dur in sp.durations:
        for di, dname in enumerate(sp.directions):
          sign = 1.0 if dname == "forward" else -1.0
          for f in sp.forces[dname]:
            rows["gait"].append(g)
            rows["phase"].append(pi)
            rows["duration"].append(dur)
            rows["direction"].append(di)
            rows["force"].append(sign * f)
  return dict(gait=np.array(rows["gait"], np.int32), phase=np.array(rows["phase"], np.int32),
              duration=np.array(rows["duration"], np.float32), direction=np.array(rows["direction"], np.int32),
              force=np.array(rows["force"], np.float32))


def queue_order(cases, pending):
  """The order in which pending cases (indices into case_table) enter the stream: the hardest
  push first (largest |force| x duration), the table's order among equals.

  Hard pushes make the long cases (a gait that takes many strikes to settle near its tolerance)
  and the quick falls above it; starting them first leaves the quick small pushes for the end,
  so the stream's last windows run fewer cases in a half-empty batch (longest-first scheduling).
  Outcomes do not depend on the order (a case's arithmetic is its own)."""
  pending = np.asarray(pending, np.int64)
  impulse = np.abs(cases["force"][pending].astype(np.float64) * cases["duration"][pending])
  return [int(c) for c in pending[np.argsort(-impulse, kind="stable")]]


def _on_host():
  """Where the setup's small eager computations run: the CPU. On a GPU each eager op is a
  program of its own to compile (tens of ms each, hundreds of them for a sweep's setup)."""
  return jax.default_device(jax.local_devices(backend="cpu")[0])


def _stack(trees):
  return jax.tree.map(lambda *a: jax.device_put(np.stack([np.asarray(x) for x in a])), *trees)


def gait_params(sp: spec_mod.SweepSpec, weights=None):
  """(stacked ControllerParams (G,), list of per-gait params) for the spec's gaits."""
  with _on_host():
    ps = [walk.default_params("dmp", weights, reset=1.0 if cond == "reset" else 0.0, **vals)
          for cond, vals in sp.gaits()]
    return _stack(ps), ps


def settle_inputs(sp: spec_mod.SweepSpec, m, gp, plist):
  """What settle_gaits takes for a sweep: (mjx.Model, its array arguments (mx, gp, cs, d, phases)
  on the device protocol.settle_device names, its static (settle_steps, window_steps, linalg,
  loops))."""
  mx, cs0, d0 = gait_starts(m, plist)
  args = (mx, gp, cs0, d0, jnp.asarray(sp.phases, float))
  if sp.settle_device == "cpu":
    args = jax.device_put(args, jax.local_devices(backend="cpu")[0])
  window_steps = int(round(1.3 / m.opt.timestep))  # one stride of the slowest gait and a margin
  return mx, args, (int(round(sp.settle_s / m.opt.timestep)), window_steps, sp.linalg, solver_loops(sp))


def solver_loops(sp: spec_mod.SweepSpec) -> physics.Loops:
  """The physics.Loops the spec's programs are compiled with (protocol.solver_loop, line_search)."""
  return physics.Loops(iterations=sp.solver_loop, line_search=sp.line_search)


def gait_starts(m, plist):
  """(mjx.Model, stacked ControllerState (G,), stacked mjx.Data (G,)): each gait's default start."""
  with _on_host():
    starts = [walk.start(m, p) for p in plist]
    cs = _stack([s[0] for s in starts])
  return rollout.put_model(m), cs, _stack([rollout.put_data(m, q, v) for _, q, v in starts])


# ----------------------------------------------------------------------------- shell


def _sharding(devs=None, plain=None):
  """(the cases' layout, the replicated layout, the device count) over devs (the local devices).

  plain: both layouts are devs[0]'s, with no mesh; by default only for a single GPU (session 11:
  on a mesh the kernel could not reuse the CPU settle's trace of a then jitted physics.step; since
  session 15 each program traces the step itself, in one pass). On the CPU the mesh is kept: there
  the kernel's compile, started earlier, competed with the settle's on 2 cores (session 10)."""
  devs = jax.local_devices() if devs is None else list(devs)
  if plain is None:
    plain = len(devs) == 1 and devs[0].platform == "gpu"
  if plain:
    one = SingleDeviceSharding(devs[0])
    return one, one, 1
  mesh = Mesh(np.array(devs), ("cases",))
  return NamedSharding(mesh, PartitionSpec("cases")), NamedSharding(mesh, PartitionSpec()), len(devs)


def spec_hash(sp: spec_mod.SweepSpec) -> str:
  """Identifies a sweep's results: everything but `chunk` and `tail_chunk`, which set the batch
  layout only, and `kernel_opt_level`, `solver_loop` and `line_search`, how its programs are compiled (the same
  arithmetic; their rounding may differ, as another card's does). Keys added since
  (converge_strikes, settle_device, ...) count only when not at their defaults, so older sweeps
  keep their hash. linalg "auto" counts as what it means here (resolve_linalg): on the CPU the
  hash of MJX's own, as before "auto" was the default."""
  sp = resolve_linalg(sp)
  later = dict(converge_strikes=0, settle_device="default", linalg="mjx", matmul_precision="default", dtype="float32")
  layout = ("chunk", "tail_chunk", "kernel_opt_level", "solver_loop", "line_search")
  doc = {k: v for k, v in sp.to_dict().items() if k not in layout and not (k in later and v == later[k])}
  return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:16]


def _git_revision():
  try:
    here = os.path.dirname(os.path.abspath(__file__))
    return subprocess.run(["git", "-C", here, "rev-parse", "HEAD"], capture_output=True, text=True,
                          timeout=5).stdout.strip() or None
  except Exception:
    return None


def _versions():
  import mujoco
  from mjxwalk import __version__
  return dict(mjxwalk=__version__, jax=jax.__version__, jaxlib=getattr(jax.lib, "__version__", None) or
              __import__("jaxlib").__version__, mujoco=mujoco.__version__, numpy=np.__version__,
              python=sys.version.split()[0])


def process_age():
  """Seconds since this process started (Linux: /proc), or None where that is not known: what a
  command spent before the sweep (Python's start, the imports, the backends' start)."""
  try:
    with open("/proc/self/stat") as f:
      start_ticks = int(f.read().rsplit(")", 1)[1].split()[19])  # field 22, starttime
    with open("/proc/uptime") as f:
      uptime = float(f.read().split()[0])
    return uptime - start_ticks / os.sysconf("SC_CLK_TCK")
  except (OSError, ValueError, IndexError):
    return None


def device_name():
  d = jax.local_devices()
  return f"{len(d)} x {d[0].device_kind} ({d[0].platform})"


class Progress:
  """A one-line progress report on stderr: chunks, cases, cases/s and ETA."""

  def __init__(self, total_cases, enabled=True, done=0):
    self.total, self.done, self.t0, self.enabled = total_cases, done, time.perf_counter(), enabled
    self.rate_cases, self.rate_t = 0, 0.0

  def update(self, n, wall):
    self.done += n
    self.rate_cases += n
    self.rate_t += wall
    if not self.enabled:
      return
    rate = self.rate_cases / max(self.rate_t, 1e-9)
    eta = (self.total - self.done) / max(rate, 1e-9)
    bar = "#" * int(30 * self.done / max(self.total, 1))
    sys.stderr.write(f"\r  [{bar:<30s}] {self.done}/{self.total} cases  {rate:,.0f} cases/s  ETA {eta:,.0f} s ")
    sys.stderr.flush()
    if self.done >= self.total:
      sys.stderr.write("\n")


def _write_npz(path, **arrays):
  """np.savez to a hidden temporary name, then an atomic rename: a kill leaves no half part."""
  tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp.npz")
  np.savez(tmp, **arrays)
  os.replace(tmp, path)


def _part_files(chunks_dir):
  """The finished part files in a results folder, in order."""
  return sorted(f for f in os.listdir(chunks_dir) if re.fullmatch(r"part_(p\d{3}_)?\d{6}\.npz", f))


def _barrier(name, timeout_s=7 * 24 * 3600):
  """Waits until every jax.distributed process gets here. The coordination service's barrier, since
  a collective (multihost_utils.sync_global_devices) gives up after 30 s on the CPU (gloo), and
  processes finish their shares minutes apart."""
  try:
    from jax._src import distributed
    client = distributed.global_state.client
  except (ImportError, AttributeError):
    client = None
  if client is None:
    from jax.experimental import multihost_utils
    multihost_utils.sync_global_devices(name)
  else:
    client.wait_at_barrier(name, timeout_in_ms=int(timeout_s * 1000))


class SweepError(RuntimeError):
  """A sweep that cannot start (e.g. an output folder holding other results)."""


def run(sp: spec_mod.SweepSpec, out: str, resume: bool = False, weights=None, progress: bool = True,
        model: str = "biped.xml", stop_after_parts: int = None, process: tuple = None, traces: str = None) -> dict:
  """Runs a sweep into folder `out` (results.csv, chunks/, manifest.json, summary.json/.md).

  resume: continue a sweep of the same config in `out`, skipping the cases already written.
  Without it, a folder that already holds results is an error (nothing is overwritten).
  stop_after_parts: return after writing this many part files (to test resuming).
  process: (index, count): run one share of the cases (every count-th runnable case from index)
  as one of `count` processes; default (jax.process_index(), jax.process_count()), so under
  jax.distributed each process takes its share. Each process writes its own part files into
  out/chunks; process 0 alone writes the manifest and, once every process has passed a barrier
  (jax.distributed) and every case is on disk (a shared folder), the results. Without a shared
  folder, copy the chunks/ folders together and rerun process 0 with resume to merge.
  traces: a folder of traced programs (aot.trace): the settle and the kernels are loaded from
  it when it holds them for these shapes and this code, else traced and written there.
  Returns the manifest (status "share_done" for a process other than 0). Every program is traced
  under protocol.matmul_precision and protocol.dtype (`numerics`), in this thread and its jobs'.
  protocol.linalg "auto" becomes what it means on this platform (resolve_linalg) before anything
  else, so the manifest, the results' hash and the kept traces record what ran.
  """
  sp = resolve_linalg(sp)
  with numerics(sp.matmul_precision, sp.dtype):
    return _run(sp, out, resume, weights, progress, model, stop_after_parts, process, traces)


def resolve_linalg(sp: spec_mod.SweepSpec, platform: str = None) -> spec_mod.SweepSpec:
  """sp with protocol.linalg "auto" replaced by what it means on platform (physics.resolve_linalg;
  default: JAX's default backend, where the kernel runs); other values are kept."""
  return dataclasses.replace(sp, linalg=physics.resolve_linalg(sp.linalg, platform))


def kernel_compiler_options(level, platform: str = None) -> tuple:
  """XLA compiler options, as (name, value) pairs, for the stream's kernel (advance) at
  protocol.kernel_opt_level: LLVM's optimization level (xla_backend_optimization_level) 0-3;
  "default": XLA's own (none set); "auto": 1 on a GPU, where it compiled the kernel 0-13 % faster at
  the same speed (two H100 hosts, session 13: 14.5 s against 16.7 s on one, 14.2-15.3 s against
  14.5-15.0 s on the other; 0.69 against 0.70 s a window of 16,384 slots; level 0 halves the
  speed), XLA's own elsewhere (on the CPU level 1 saved no compile and ran slower).
  platform: a JAX platform name, default JAX's default backend."""
  if level == "auto":
    level = 1 if (platform or jax.default_backend()) == "gpu" else "default"
  return () if level == "default" else (("xla_backend_optimization_level", int(level)),)


def matmul_precision(name: str):
  """jax.default_matmul_precision for a protocol.matmul_precision ("default": JAX's own)."""
  return contextlib.nullcontext() if name == "default" else jax.default_matmul_precision(name)


@contextlib.contextmanager
def numerics(matmul: str, dtype: str):
  """The settings a sweep's programs are traced and run under: protocol.matmul_precision
  (matmul_precision) and protocol.dtype ("float64": jax.enable_x64, so MJX's model and data and
  the controller's parameters and state are float64). JAX's config is per thread."""
  with matmul_precision(matmul), jax.enable_x64(dtype == "float64"):
    yield


def _run(sp, out, resume, weights, progress, model, stop_after_parts, process, traces):
  from mjxwalk import analysis
  t_all, age = time.perf_counter(), process_age()
  chunks_dir = os.path.join(out, "chunks")
  man_path = os.path.join(out, "manifest.json")
  h = spec_hash(sp)
  p_index, p_count = process or (jax.process_index(), jax.process_count())
  if not 0 <= p_index < p_count:
    raise SweepError(f"process index {p_index} is not in 0..{p_count - 1}")
  lead = p_index == 0
  if os.path.exists(man_path):
    with open(man_path) as f:
      old = json.load(f)
    if old.get("spec_hash") != h:
      raise SweepError(f"{out} holds results of another config ({old.get('spec', {}).get('name')!r}); "
                       f"choose another --out")
    if not resume and lead:
      raise SweepError(f"{out} already holds results of this sweep; pass --resume to continue it, "
                       f"or choose another --out")
  elif resume and lead and os.path.isdir(out) and os.listdir(out):
    raise SweepError(f"{out} has no manifest.json: not a sweep folder to resume")
  os.makedirs(chunks_dir, exist_ok=True)

  m = biped.load_model(model, **sp.solver_options())
  ix = biped.Index.of(m)
  gp, plist = gait_params(sp, weights)
  cases = case_table(sp)
  n_cases = cases["force"].size
  case_sh, repl, n_dev = _sharding()
  chunk = int(np.ceil(sp.chunk / n_dev) * n_dev)
  manifest = dict(spec=sp.to_dict(), spec_hash=h, versions=_versions(), device=device_name(), devices=n_dev,
                  git_revision=_git_revision(), cases=int(n_cases), chunk=chunk, processes=p_count,
                  kernel_compiler_options=dict(kernel_compiler_options(sp.kernel_opt_level)), status="running",
                  timings=dict(before_run_s=age))
  if lead:
    analysis.write_json(man_path, manifest)

  # Steady gaits and snapshots, all gaits vmapped in one program (on the sweep's device, or the
  # CPU), their start states computed, traced, compiled and run in a thread once the stream's
  # kernel is traced: its shapes are known without them (gait_shapes, snapshot_shapes), so that
  # this Python work overlaps the kernel's XLA compile, which then starts sooner.
  t0 = time.perf_counter()
  snaps_shape = snapshot_shapes(ix, *gait_shapes(m, plist), len(sp.phases))
  t_sh = time.perf_counter()
  pre_args = (jax.device_put(rollout.put_model(m), repl), ix, jax.device_put(gp, repl), snaps_shape)
  win_steps = int(round(sp.window_s / m.opt.timestep))
  # The tail's program (fewer slots) traces in a thread once the settle is traced, and compiles
  # once the stream's kernel has: two XLA compiles at once each took longer (the kernel's 23-28 s
  # against 17 s alone on one H100 host, session 13), and the tail is only wanted at the end.
  tail = tail_size(chunk, sp.tail_chunk, n_dev)
  jobs, kernel_compiled = {}, threading.Event()
  start_tail = lambda: jobs.setdefault("tail", _Job(_precompile, *pre_args, tail, win_steps, repl, case_sh, sp, traces,
                                                    None, kernel_compiled))
  start_settle = lambda: jobs.setdefault("settle", _Job(_settle_job, sp, m, ix, gp, plist, snaps_shape, traces,
                                                        start_tail if tail else None))
  t_tr = time.perf_counter()
  try:
    pre, kernel = _precompile(*pre_args, chunk, win_steps, repl, case_sh, sp, traces, traced_then=start_settle)
  finally:
    kernel_compiled.set()
  t_w = time.perf_counter()
  manifest["timings"].update(before_setup_s=t0 - t_all, setup_s=t_tr - t0, setup_shapes_s=t_sh - t0,
                             precompile_s=t_w - t_tr, **pre)
  (ok, snap_cs, snap_d, visited, ref, _), settle_times = jobs["settle"].result()
  settle_loaded = settle_times.pop("settle_loaded")
  manifest["timings"].update(settle_times, settle_wait_s=time.perf_counter() - t_w)
  if traces is not None:
    manifest["timings"]["traces_loaded"] = dict(settle=settle_loaded, kernel=pre["advance_loaded"])
  tail_job = jobs.get("tail")
  snaps = Snapshots(cs=snap_cs, d=snap_d, ref=ref)
  ok, visited = np.asarray(ok), np.asarray(visited)
  manifest["timings"]["settle_s"] = time.perf_counter() - t0
  manifest["gaits"] = [dict(condition=c, params=v, steady=bool(ok[g]), phases_visited=int(visited[g].sum()))
                       for g, (c, v) in enumerate(sp.gaits())]

  run_idx = np.flatnonzero(ok[cases["gait"]] & visited[cases["gait"], cases["phase"]])
  finished = set()
  for f in _part_files(chunks_dir):
    with np.load(os.path.join(chunks_dir, f), allow_pickle=False) as z:
      finished.update(int(c) for c in z["case"])
  share = run_idx[p_index::p_count]
  pending = queue_order(cases, [int(c) for c in share if int(c) not in finished])
  part_name = PART.format if p_count == 1 else functools.partial(PART_OF.format, p_index)
  own = [f for f in _part_files(chunks_dir) if f == part_name(int(f[-10:-4]))]  # this process's parts
  stats = _stream(kernel, pre_args[0], pre_args[2], jax.device_put(snaps, repl), cases, pending,
                  chunk, case_sh, sp, m.opt.timestep, chunks_dir, len(own), stop_after_parts,
                  Progress(share.size, progress, done=share.size - len(pending)), part_name, tail, tail_job)
  manifest["timings"].update(stats, total_s=time.perf_counter() - t_all)
  manifest["cases_run"] = int(run_idx.size)
  if p_count > 1 and jax.process_count() > 1:
    _barrier(f"mjxwalk-sweep-{h}")  # every process has written its share
  if not lead:
    return dict(manifest, status="share_done", share=int(share.size))
  written = set()
  for f in _part_files(chunks_dir):
    with np.load(os.path.join(chunks_dir, f), allow_pickle=False) as z:
      written.update(int(c) for c in z["case"])
  if not set(int(c) for c in run_idx) <= written:
    manifest["status"] = "interrupted"
    analysis.write_json(man_path, manifest)
    return manifest
  table = assemble(cases, ok, visited, chunks_dir)
  manifest["cases_converged"] = int(((table["status"] == TOLERATED) & (table["steps"] < sp.steps_after)).sum())
  write_results_csv(os.path.join(out, "results.csv"), sp, table)
  manifest["status"] = "done"
  manifest["timings"]["total_s"] = total = time.perf_counter() - t_all
  # Early exit's worth: the steps every run case would cost without it (its whole horizon), per second.
  full = int(run_idx.size) * int(np.ceil(sp.horizon_s / sp.window_s)) * int(round(sp.window_s / m.opt.timestep))
  manifest["timings"].update(full_length_steps=full, effective_env_steps_per_s=full / total if total > 0 else None)
  analysis.write_json(man_path, manifest)
  analysis.write_summary(out, sp, table, manifest)
  return manifest


def _stream(kernel, mx, gp, snaps, cases, pending, chunk, case_sh, sp, dt, chunks_dir, part0, stop_after_parts, bar,
            part_name=PART.format, tail=0, tail_job=None):
  """The host loop of stream compaction: advance all slots a window (kernel(mx, gp, slots), from
  _precompile), retire the finished cases, refill their slots with pending ones; write a part
  file per `chunk` retired cases.
  tail > 0: once no case is pending and at most `tail` are in flight, the loop goes on with
  `tail` slots, if tail_job (their programs' compile, a _Job) is done: it never waits for it."""
  win = int(round(sp.window_s / dt))
  max_windows = int(np.ceil(sp.horizon_s / sp.window_s))
  steps_after, converge_after = jnp.int32(sp.steps_after), jnp.int32(sp.converge_strikes)
  put = lambda a: jax.device_put(jnp.asarray(a), case_sh)
  queue = collections.deque(pending)
  n_slots = chunk
  rest = pending[0] if pending else 0  # an empty slot idles on this case's (walking) snapshot, unpushed

  def take_cases(mask_np):
    k = int(mask_np.sum())
    new = [queue.popleft() for _ in range(min(k, len(queue)))]
    idx = np.full(mask_np.size, -1, np.int64)
    idx[np.flatnonzero(mask_np)[:len(new)]] = new
    take = idx >= 0
    src = np.where(take, idx, rest)
    return take, idx, src

  # Start every slot empty, from the first case's snapshot, then fill.
  take, idx, src = take_cases(np.ones(n_slots, bool))
  slots = refill(snaps, _empty_slots(snaps, n_slots, put), put(np.ones(n_slots, bool)),
                 put(idx.astype(np.int32)), put(cases["gait"][src]), put(cases["phase"][src]),
                 put(np.where(take, cases["force"][src], 0.0).astype(np.float32)), put(cases["duration"][src]),
                 steps_after, converge_after)
  buf = {k: [] for k in ("case",) + CHUNK_FIELDS}
  part, parts_written, windows, t_first, slot_steps, busy_steps = part0, 0, 0, None, 0, 0
  window_log, t_tail = [], 0.0
  t_start = time.perf_counter()
  while True:
    active = idx >= 0  # the slots' cases as last set on the host (refill), not read back
    if not active.any():
      break
    if tail_job is not None and active.sum() <= tail < n_slots and not queue and tail_job.done():
      # Nothing pending and few cases left: carry on with `tail` slots, the cases in flight first.
      t0, n_slots = time.perf_counter(), tail
      kernel = tail_job.result()[1]  # (raises its compile's errors, if any)
      live = np.flatnonzero(active)
      keep = np.concatenate([live, np.full(n_slots - live.size, live[0])])
      idx = np.where(np.arange(n_slots) < live.size, idx[keep], -1)  # the padding: copies, no case
      slots = jax.device_put(_compact(slots, put(keep.astype(np.int32))), case_sh)
      slots = slots.replace(case=put(idx.astype(np.int32)))
      active = idx >= 0
      t_tail += time.perf_counter() - t0
    tw = time.perf_counter()
    slots = kernel(mx, gp, slots)
    res = jax.device_get(_harvest(slots, max_windows))
    windows += 1
    slot_steps += n_slots * win
    busy_steps += int(active.sum()) * win
    window_log.append((n_slots, int(active.sum()), round(time.perf_counter() - tw, 4)))
    if t_first is None:
      t_first = time.perf_counter() - tw
    case_np, done_np = res[0], res[1] & (res[0] >= 0)
    for k, name in enumerate(CHUNK_FIELDS):
      buf[name].append(np.asarray(res[2 + k])[done_np])
    buf["case"].append(case_np[done_np])
    bar.update(int(done_np.sum()), time.perf_counter() - tw)
    n_buf = sum(a.size for a in buf["case"])
    flush = n_buf >= chunk or (not queue and not (active & ~done_np).any())
    if flush and n_buf:
      arrays = {k: np.concatenate(v) for k, v in buf.items()}
      arrays["fall_time"] = arrays["fall_time"].astype(np.float32)
      _write_npz(os.path.join(chunks_dir, part_name(part)), **arrays)
      part += 1
      parts_written += 1
      buf = {k: [] for k in buf}
      if stop_after_parts is not None and parts_written >= stop_after_parts:
        break
    if done_np.any() or not queue:
      retire = done_np | (case_np < 0)
      take, idx, src = take_cases(retire)
      keep_idx = np.where(retire & ~take, -1, case_np)  # retired slots with nothing new go empty
      idx = np.where(take, idx, keep_idx)
      # Every retired slot restarts from a snapshot, an empty one unpushed: a fallen robot left to
      # thrash would hold the vmapped constraint solver at its iteration limit for the whole batch.
      slots = refill(snaps, slots.replace(case=put(keep_idx.astype(np.int32))), put(retire),
                     put(idx.astype(np.int32)), put(cases["gait"][src]), put(cases["phase"][src]),
                     put(np.where(take, cases["force"][src], 0.0).astype(np.float32)),
                     put(cases["duration"][src]), steps_after, converge_after)
  wall = time.perf_counter() - t_start
  tail_pre = tail_job.result()[0] if tail_job is not None else None  # none left compiling behind our back
  return dict(stream_s=wall, first_window_s=t_first, windows=windows, slot_steps=int(slot_steps),
              busy_steps=int(busy_steps), env_steps_per_s=slot_steps / wall if wall > 0 else None,
              slot_utilisation=busy_steps / slot_steps if slot_steps else None,
              tail_slots=tail or None, tail_switch_s=t_tail, tail_precompile=tail_pre,
              window_log=dict(columns=["slots", "cases", "seconds"], rows=window_log))


class _Job:
  """fn(*args) run in a thread: done() says whether it has ended, result() waits for its result
  (or raises its error). XLA's compile and run release the GIL, so another thread may compile
  meanwhile. It traces under the caller's matmul precision and x64 setting (JAX's config is per
  thread)."""

  def __init__(self, fn, *args):
    self._box = {}
    precision = jax.config.jax_default_matmul_precision or "default"
    dtype = "float64" if jax.config.jax_enable_x64 else "float32"
    self._thread = threading.Thread(target=self._work, args=(fn, args, precision, dtype), daemon=True)
    self._thread.start()

  def _work(self, fn, args, precision, dtype):
    try:
      with numerics(precision, dtype):
        self._box["out"] = jax.block_until_ready(fn(*args))
    except BaseException as e:  # handed to the caller
      self._box["err"] = e

  def done(self):
    return not self._thread.is_alive()

  def result(self):
    self._thread.join()
    if "err" in self._box:
      raise self._box["err"]
    return self._box["out"]


def tail_size(chunk, tail_chunk, n_dev=1):
  """The stream's tail batch size: tail_chunk rounded up to a multiple of n_dev, or 0 (none) for
  tail_chunk 0 or >= chunk. One size: each would trace in a thread of this process, and on the
  host (session 6, one H100) three such threads took the GIL from the stream's loop (its first
  window 3.8 s instead of 1.0) and, cold, each other's CPU (compiles of 32-39 s)."""
  n = int(np.ceil(tail_chunk / n_dev) * n_dev)
  return n if 0 < tail_chunk and n < chunk else 0


def gait_shapes(m, plist):
  """The shapes and dtypes gait_starts(m, plist) gives its stacked (G,) ControllerState and
  mjx.Data, without computing them (their start needs a few dozen small compiles)."""
  cs = jax.eval_shape(lambda: controller.init_state(plist[0], walk.START_PHASE))  # as walk.start
  with _on_host():
    d = rollout.put_data(m, m.qpos0, np.zeros(m.nv))  # MJX's shapes are the model's, not the state's
  stack = lambda a: jax.ShapeDtypeStruct((len(plist),) + a.shape, a.dtype)
  return jax.tree.map(stack, cs), jax.tree.map(stack, d)


def snapshot_shapes(ix, cs, d, n_phases: int) -> Snapshots:
  """The shapes settle_gaits(mx, ix, gp, cs, d, phases, ...) gives its snapshots, from those of
  its cs and d (G,) and the number of phases, without tracing it: cs and d (G, P), ref (G, 2, D)."""
  grow = lambda a: jax.ShapeDtypeStruct(a.shape[:1] + (n_phases,) + a.shape[1:], a.dtype)
  ref = jax.eval_shape(jax.vmap(lambda c, x: rollout.strike_state(ix, c, x)), cs, d)
  return Snapshots(cs=jax.tree.map(grow, cs), d=jax.tree.map(grow, d),
                   ref=jax.ShapeDtypeStruct(ref.shape[:1] + (2,) + ref.shape[1:], ref.dtype))


def _signature(tree):
  return jax.tree.structure(tree).num_leaves, [(tuple(a.shape), str(a.dtype)) for a in jax.tree.leaves(tree)]


def _settle_job(sp, m, ix, gp, plist, snaps_shape, traces=None, traced_then=None):
  """settle_gaits for the sweep sp (its inputs from settle_inputs), traced (from the folder traces
  when it is there), compiled and run; calls traced_then() once it is traced. Returns (its
  outputs, the seconds each part took). Its snapshots must have snaps_shape, which the stream's
  kernels were compiled for."""
  t0 = time.perf_counter()
  _, args, steps = settle_inputs(sp, m, gp, plist)
  t1 = time.perf_counter()
  prog = aot.trace(settle_gaits, args, {1: ix, 6: steps[0], 7: steps[1], 8: steps[2], 9: steps[3]}, traces)
  t2 = time.perf_counter()
  got = Snapshots(*prog.out_info[1:3], prog.out_info[4])
  if _signature(got) != _signature(snaps_shape):
    raise RuntimeError("sweep: the settle's snapshots are not shaped as snapshot_shapes said (a bug)")
  if traced_then is not None:
    traced_then()
  compiled = prog.compile()
  t3 = time.perf_counter()
  out = jax.block_until_ready(compiled(*args))
  return out, dict(settle_inputs_s=t1 - t0, settle_trace_s=t2 - t1, settle_compile_s=t3 - t2,
                   settle_run_s=time.perf_counter() - t3, settle_loaded=prog.hit)


def _precompile(mx, ix, gp, snaps_shape: Snapshots, n_slots, win, repl, case_sh, sp, traces=None, traced_then=None,
                compile_after=None):
  """Compiles refill and advance for the stream's shapes and layouts, so that the stream's calls
  find them compiled: advance traced on the slots' shapes (refill's, laid out over case_sh),
  from the folder traces when it is there (aot.trace), then compiled while refill compiles and
  runs once, in a thread, on stand-in inputs (zeros shaped like the snapshots). Calls
  traced_then() once advance is traced (before its compile). Returns (the seconds each part
  took, the kernel: (mx, gp, slots) -> slots a window later)."""
  t0 = time.perf_counter()
  snaps = jax.device_put(jax.tree.map(lambda a: np.zeros(a.shape, a.dtype), snaps_shape), repl)
  put = lambda a: jax.device_put(jnp.asarray(a), case_sh)
  col = lambda dt: put(np.zeros(n_slots, dt))
  fill = lambda: refill(snaps, _empty_slots(snaps, n_slots, put), col(bool), col(np.int32), col(np.int32),
                        col(np.int32), col(np.float32), col(np.float32), jnp.int32(sp.steps_after),
                        jnp.int32(sp.converge_strikes))
  # laid out as refill lays them out (an empty leaf, such as a Data field of size 0, replicated)
  slots = jax.tree.map(lambda a: jax.ShapeDtypeStruct(a.shape, a.dtype, sharding=case_sh if a.size else repl),
                       jax.eval_shape(fill))
  t1 = time.perf_counter()
  prog = aot.trace(advance, (mx, gp, slots), {1: ix, 4: win, "linalg": sp.linalg, "loops": solver_loops(sp)}, traces)
  t2 = time.perf_counter()
  if traced_then is not None:
    traced_then()
  filled = _Job(lambda: (jax.block_until_ready(fill()), time.perf_counter())[1])
  if compile_after is not None:
    compile_after.wait()
  t_c = time.perf_counter()
  compiled = prog.compile(kernel_compiler_options(sp.kernel_opt_level))
  t3 = time.perf_counter()
  t_fill = filled.result()
  times = dict(slots_trace_s=t1 - t0, advance_trace_s=t2 - t1, advance_compile_s=t3 - t_c, compile_wait_s=t_c - t2,
               refill_compile_s=t_fill - t2, refill_wait_s=time.perf_counter() - t3, advance_loaded=prog.hit)
  return times, compiled


@jax.jit
def _compact(slots: Slots, keep):
  """The slots at indices keep (the stream's tail: fewer slots)."""
  return jax.tree.map(lambda a: a[keep], slots)


def _empty_slots(snaps: Snapshots, n, put):
  """Slots holding snapshot (0, 0) and no case, the right shapes to refill, laid out (sharded) as
  every later batch is, so refill compiles once per sweep."""
  return jax.tree.map(put, _empty(snaps, n))


@functools.partial(jax.jit, static_argnames=("n",))
def _empty(snaps: Snapshots, n):  # one program (eager, its ops would each compile on their own)
  z = jnp.zeros(n, jnp.int32)
  cs = _tree_index(snaps.cs, z, z)
  d = _tree_index(snaps.d, z, z)
  return Slots(case=jnp.full(n, -1, jnp.int32), gait=z, cs=cs, d=d,
               push=rollout.Push(force=jnp.zeros(n), t_start=d.time, duration=jnp.zeros(n)),
               sm=jax.vmap(lambda t0, ref: rollout.init_summary(1, t0, 1, ref, 0))(d.time, snaps.ref[z]), windows=z)


def assemble(cases, ok, visited, chunks_dir):
  """The full case table with outcomes: run cases from the part files, the rest marked."""
  n = cases["force"].size
  status = np.where(ok[cases["gait"]], UNVISITED, NO_GAIT).astype(np.int32)
  steps = np.zeros(n, np.int32)
  fall_time = np.full(n, np.nan, np.float32)
  fall_cause = np.zeros(n, np.int32)
  for f in _part_files(chunks_dir):
    with np.load(os.path.join(chunks_dir, f), allow_pickle=False) as z:
      c = z["case"]
      status[c], steps[c], fall_cause[c] = z["status"], z["steps"], z["fall_cause"]
      fall_time[c] = np.where(np.isfinite(z["fall_time"]), z["fall_time"], np.nan)
  return dict(cases, status=status, steps=steps, fall_time=fall_time, fall_cause=fall_cause)


RESULT_COLUMNS = ("case", "condition", "params", "phase_rad", "duration_s", "direction", "force_N", "status",
                  "steps_after", "fall_time_s", "fall_cause")


def write_results_csv(path, sp, table):
  """One row per case; `params` is `name=value;...` for the swept controller parameters."""
  gaits = sp.gaits()
  tmp = path + ".tmp"
  with open(tmp, "w") as f:
    f.write(",".join(RESULT_COLUMNS) + "\n")
    for i in range(table["force"].size):
      cond, vals = gaits[table["gait"][i]]
      params = ";".join(f"{k}={v:g}" for k, v in sorted(vals.items()))
      ft = table["fall_time"][i]
      f.write(f"{i},{cond},{params},{sp.phases[table['phase'][i]]:.4f},{table['duration'][i]:.4f},"
              f"{sp.directions[table['direction'][i]]},{table['force'][i]:.4f},{STATUS[table['status'][i]]},"
              f"{table['steps'][i]},{'' if np.isnan(ft) else f'{ft:.4f}'},"
              f"{biped.FALL_CAUSES[table['fall_cause'][i]]}\n")
  os.replace(tmp, path)


def results_path(folder):
  """A finished sweep folder's results.csv, or its gzipped copy (figures/ keeps those); None if neither."""
  return next((p for p in (os.path.join(folder, f) for f in ("results.csv", "results.csv.gz")) if os.path.isfile(p)), None)


def read_results_csv(path):
  """The results table of write_results_csv as a dict of numpy arrays (strings kept as str); a
  path ending in .gz is read through gzip (figures/ keeps its results that way)."""
  import gzip
  with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
    header = f.readline().strip().split(",")
    rows = [line.rstrip("\n").split(",") for line in f]
  cols = {h: [r[i] for r in rows] for i, h in enumerate(header)}
  num = ("phase_rad", "duration_s", "force_N")
  out = {h: (np.array([float(x) for x in v]) if h in num else np.array(v)) for h, v in cols.items()}
  out["steps_after"] = np.array([int(x) for x in cols["steps_after"]])
  out["fall_time_s"] = np.array([float(x) if x else np.nan for x in cols["fall_time_s"]])
  return out
