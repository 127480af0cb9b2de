"""The sweep's compiled programs and their inputs: the batch of slots in flight, the snapshots
cases start from, `refill` (start cases in slots), `advance` (every slot a window of physics
steps: the kernel), their layouts over the local devices, and compiling them ahead of the stream
(traced once, from a folder of kept traces where one is given, compiled in threads).
"""

import contextlib
import dataclasses
import functools
import threading
import time

import jax
import jax.numpy as jnp
import numpy as np
from jax.sharding import Mesh, NamedSharding, PartitionSpec, SingleDeviceSharding
from mujoco import mjx

from mjxwalk.base import aot
from mjxwalk.base._pytree import pytree_dataclass
from mjxwalk.base.status import Status
from mjxwalk.core import biped, physics, rollout
from mjxwalk.core.controller import ControllerParams, ControllerState
from mjxwalk.robot import variants
from mjxwalk.robot.gait import SNAPSHOT_WINDOW_S, gait_starts, settle_gaits, tree_index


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
def refill(
  snaps: Snapshots,
  slots: Slots,
  take,
  case,
  gait,
  phase,
  force,
  duration,
  steps_after,
  converge_after,
  band_scale=None,
  repeat_bands=0.0,
) -> Slots:
  """Starts new cases in the slots where take (C,) is set, each from its (gait, phase) snapshot.

  The push of force (N, signed) for duration (s) starts at the snapshot's time. A case is done
  after steps_after heel strikes (a scalar, or one count per slot), or after converge_after (> 0)
  consecutive ones back on its gait's steady band (rollout.Summary; band_scale (D,): a factor on
  the band per component, None: ones; repeat_bands: see rollout.Summary).
  """
  cs = tree_index(snaps.cs, gait, phase)
  d = tree_index(snaps.d, gait, phase)
  stop = jnp.broadcast_to(steps_after, case.shape)  # one count for all, or one per slot
  sm = jax.vmap(lambda t0, ref, n: rollout.init_summary(1, t0, n, ref, converge_after, band_scale, repeat_bands))(
    d.time, snaps.ref[gait], stop
  )
  fresh = Slots(
    case=case,
    gait=gait,
    cs=cs,
    d=d,
    push=rollout.Push(force=force, t_start=d.time, duration=duration),
    sm=sm,
    windows=jnp.zeros_like(case),
  )
  pick = lambda new, old: jnp.where(take.reshape(take.shape + (1,) * (old.ndim - 1)), new, old)
  return jax.tree.map(pick, fresh, slots)


@functools.partial(jax.jit, static_argnames=("ix", "window_steps", "unroll", "linalg", "loops"))
def advance(
  m,
  ix,
  gait_p: ControllerParams,
  slots: Slots,
  window_steps: int,
  unroll: int = 1,
  linalg: str = "mjx",
  loops: physics.Loops = physics.UNROLLED,
) -> Slots:
  """Runs every slot window_steps physics steps (a finished case's summary no longer changes);
  m: an mjx.Model, or a variants.Batched one of a variant per gait; linalg: physics.LINALG;
  loops: physics.Loops."""
  p = tree_index(gait_p, slots.gait)
  v = variants.values_at(m, slots.gait)  # each slot's model variant (none for a plain model)
  step = jax.vmap(
    lambda p, v, push, carry: rollout.tick(variants.model_of(m, v), ix, p, push, carry, linalg, loops)[0]
  )  # the batch inside the loop
  (cs, d, sm), _ = jax.lax.scan(
    lambda carry, _: (step(p, v, slots.push, carry), None),
    (slots.cs, slots.d, slots.sm),
    None,
    length=window_steps,
    unroll=unroll,
  )
  return slots.replace(cs=cs, d=d, sm=sm, windows=slots.windows + 1)


@jax.jit
def harvest(slots: Slots, max_windows):
  """What the host loop reads after a window: (case, done, *outcome) per slot, in one program."""
  return (slots.case, slots.sm.done() | (slots.windows >= max_windows)) + tuple(outcome(slots.sm))


def outcome(sm: rollout.Summary):
  """(status, steps, fall time since the push, fall cause) of finished summaries."""
  status = jnp.where(
    (sm.steps >= sm.stop_after) | sm.converged(),
    int(Status.TOLERATED),
    jnp.where(
      sm.fall_cause == biped.FALL_DIVERGED,
      int(Status.DIVERGED),
      jnp.where(sm.fell, int(Status.FELL), int(Status.TIMEOUT)),
    ),
  )
  return status, sm.steps, sm.fall_time - sm.t0, sm.fall_cause


def settle_inputs(sp, m, gp, plist, models=None, mx=None):
  """What settle_gaits takes for a sweep: (mjx.Model, its array arguments (mx, gp, cs, d, phases)
  on the device protocol.settle_device names, its static (settle_steps, window_steps, linalg,
  loops)). models: each gait's model variant (gait.gait_models), or None; mx: their model when it
  is built already (the kernel's)."""
  mx, cs0, d0 = gait_starts(m, plist, models, mx)
  args = (mx, gp, cs0, d0, jnp.asarray(sp.phases, float))
  if sp.settle_device == "cpu":
    args = jax.device_put(args, jax.local_devices(backend="cpu")[0])
  window_steps = int(round(SNAPSHOT_WINDOW_S / m.opt.timestep))
  return mx, args, (int(round(sp.settle_s / m.opt.timestep)), window_steps, sp.linalg, solver_loops(sp))


def solver_loops(sp) -> physics.Loops:
  """The physics.Loops the spec's programs are compiled with (protocol.solver_loop, line_search)."""
  return physics.Loops(iterations=sp.solver_loop, line_search=sp.line_search)


def sharding(devs=None, plain=None):
  """(the cases' layout, the replicated layout, the device count) over devs (the local devices).

  plain: both layouts are devs[0]'s, with no mesh; by default only for a single GPU, where a mesh
  adds nothing and the programs compile a little sooner without one. On the CPU (one XLA device
  per core) and on several GPUs the cases are sharded over a 1-d mesh "cases"."""
  devs = jax.local_devices() if devs is None else list(devs)
  if plain is None:
    plain = len(devs) == 1 and devs[0].platform == "gpu"
  if plain:
    one = SingleDeviceSharding(devs[0])
    return one, one, 1
  mesh = Mesh(np.array(devs), ("cases",))
  return NamedSharding(mesh, PartitionSpec("cases")), NamedSharding(mesh, PartitionSpec()), len(devs)


def resolve_linalg(sp, platform: str = None):
  """sp with protocol.linalg "auto" replaced by what it means on platform (physics.resolve_linalg;
  default: JAX's default backend, where the kernel runs); other values are kept."""
  return dataclasses.replace(sp, linalg=physics.resolve_linalg(sp.linalg, platform))


def kernel_compiler_options(level, platform: str = None) -> tuple:
  """XLA compiler options, as (name, value) pairs, for the stream's kernel (advance) at
  protocol.kernel_opt_level: LLVM's optimization level (xla_backend_optimization_level) 0-3;
  "default": XLA's own (none set); "auto": 1 on a GPU, where the kernel compiles sooner at the
  same speed, XLA's own elsewhere (on the CPU level 1 runs slower). Measurements:
  docs/performance.md. platform: a JAX platform name, default JAX's default backend."""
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


class Job:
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
  tail_chunk 0 or >= chunk. One size only: each size is a program traced in a thread of this
  process, and several such threads take the GIL from the stream's host loop."""
  n = int(np.ceil(tail_chunk / n_dev) * n_dev)
  return n if 0 < tail_chunk and n < chunk else 0


def snapshot_shapes(ix, cs, d, n_phases: int) -> Snapshots:
  """The shapes settle_gaits(mx, ix, gp, cs, d, phases, ...) gives its snapshots, from those of
  its cs and d (G,) and the number of phases, without tracing it: cs and d (G, P), ref (G, L, D)."""
  grow = lambda a: jax.ShapeDtypeStruct(a.shape[:1] + (n_phases,) + a.shape[1:], a.dtype)
  ref = jax.eval_shape(jax.vmap(lambda c, x: rollout.strike_state(ix, c, x)), cs, d)
  return Snapshots(
    cs=jax.tree.map(grow, cs),
    d=jax.tree.map(grow, d),
    ref=jax.ShapeDtypeStruct(ref.shape[:1] + (len(ix.legs),) + ref.shape[1:], ref.dtype),
  )


def _signature(tree):
  return jax.tree.structure(tree).num_leaves, [(tuple(a.shape), str(a.dtype)) for a in jax.tree.leaves(tree)]


def settle_job(sp, m, ix, gp, plist, snaps_shape, traces=None, traced_then=None, models=None, mx=None):
  """settle_gaits for the sweep sp (its inputs from settle_inputs), traced (from the folder traces
  when it is there), compiled and run; calls traced_then() once it is traced. Returns (its
  outputs, the seconds each part took). Its snapshots must have snaps_shape, which the stream's
  kernels were compiled for."""
  t0 = time.perf_counter()
  _, args, steps = settle_inputs(sp, m, gp, plist, models, mx)
  t1 = time.perf_counter()
  static = dict(ix=ix, settle_steps=steps[0], window_steps=steps[1], linalg=steps[2], loops=steps[3])
  prog = aot.trace(settle_gaits, args, static, traces)
  t2 = time.perf_counter()
  got = Snapshots(*prog.out_info[1:3], prog.out_info[4])
  if _signature(got) != _signature(snaps_shape):
    raise RuntimeError("sweep: the settle's snapshots are not shaped as snapshot_shapes said (a bug)")
  if traced_then is not None:
    traced_then()
  compiled = prog.compile()
  t3 = time.perf_counter()
  out = jax.block_until_ready(compiled(*args))
  return out, dict(
    settle_inputs_s=t1 - t0,
    settle_trace_s=t2 - t1,
    settle_compile_s=t3 - t2,
    settle_run_s=time.perf_counter() - t3,
    settle_loaded=prog.hit,
  )


def precompile(
  mx, ix, gp, snaps_shape: Snapshots, n_slots, win, repl, case_sh, sp, traces=None, traced_then=None, compile_after=None
):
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
  fill = lambda: refill(
    snaps,
    empty_slots(snaps, n_slots, put),
    col(bool),
    col(np.int32),
    col(np.int32),
    col(np.int32),
    col(np.float32),
    col(np.float32),
    jnp.int32(sp.steps_after),
    jnp.int32(sp.converge_strikes),
  )
  # laid out as refill lays them out (an empty leaf, such as a Data field of size 0, replicated)
  slots = jax.tree.map(
    lambda a: jax.ShapeDtypeStruct(a.shape, a.dtype, sharding=case_sh if a.size else repl), jax.eval_shape(fill)
  )
  t1 = time.perf_counter()
  prog = aot.trace(
    advance, (mx, gp, slots), dict(ix=ix, window_steps=win, linalg=sp.linalg, loops=solver_loops(sp)), traces
  )
  t2 = time.perf_counter()
  if traced_then is not None:
    traced_then()

  def fill_once():  # refill's compile and one run; returns when it ended
    jax.block_until_ready(fill())
    return time.perf_counter()

  filled = Job(fill_once)
  if compile_after is not None:
    compile_after.wait()
  t_c = time.perf_counter()
  compiled = prog.compile(kernel_compiler_options(sp.kernel_opt_level))
  t3 = time.perf_counter()
  t_fill = filled.result()
  times = dict(
    slots_trace_s=t1 - t0,
    advance_trace_s=t2 - t1,
    advance_compile_s=t3 - t_c,
    compile_wait_s=t_c - t2,
    refill_compile_s=t_fill - t2,
    refill_wait_s=time.perf_counter() - t3,
    advance_loaded=prog.hit,
  )
  return times, compiled


@jax.jit
def compact(slots: Slots, keep):
  """The slots at indices keep (the stream's tail: fewer slots)."""
  return jax.tree.map(lambda a: a[keep], slots)


def empty_slots(snaps: Snapshots, n, put):
  """Slots holding snapshot (0, 0) and no case, the right shapes to refill, laid out (sharded) as
  every later batch is, so refill compiles once per sweep."""
  return jax.tree.map(put, _empty(snaps, n))


@functools.partial(jax.jit, static_argnames=("n",))
def _empty(snaps: Snapshots, n):  # one program (eager, its ops would each compile on their own)
  z = jnp.zeros(n, jnp.int32)
  cs = tree_index(snaps.cs, z, z)
  d = tree_index(snaps.d, z, z)
  return Slots(
    case=jnp.full(n, -1, jnp.int32),
    gait=z,
    cs=cs,
    d=d,
    push=rollout.Push(force=jnp.zeros(n), t_start=d.time, duration=jnp.zeros(n)),
    sm=jax.vmap(lambda t0, ref: rollout.init_summary(1, t0, 1, ref, 0))(d.time, snaps.ref[z]),
    windows=z,
  )
