"""MJX's step with its constraint solver's loops unrolled: the same arithmetic, no loop.

`mjx.step` (MuJoCo MJX 3.17, JAX implementation) runs its Newton/CG solver in a
`lax.while_loop` that stops once every case of the batch has converged or `opt.iterations` is
reached, and each iteration's line search in a `lax.scan` of `opt.ls_iterations` turns whose
body is a `lax.cond` (under vmap, a select of both branches). Under vmap each loop is one loop
for the whole batch, and on a GPU each of its turns is a round trip to the host (the loop's
predicate or counter is read there before the next turn is launched), so with the few
iterations a sweep uses the loops cost more than their arithmetic. `solve` unrolls both into
masked turns: a case whose loop condition is false keeps its context, exactly as inside the
vmapped loops, so the result is the same (to float reassociation) for every case; only the
loops are gone. `step` is `mjx.step` with this solver: the same stages of
mujoco.mjx._src.forward, in the same order.

MJX's private solver pieces are used as they are; mujoco-mjx is pinned (pyproject.toml), and
tests/test_physics.py checks `step` against `mjx.step` and MuJoCo C.
"""

import contextlib
import threading

import jax
import jax.numpy as jnp
from mujoco import mjx
from mujoco.mjx._src import forward as mjx_forward
from mujoco.mjx._src import math as mjx_math
from mujoco.mjx._src import sensor as mjx_sensor
from mujoco.mjx._src import solver as mjx_solver
from mujoco.mjx._src.types import IntegratorType, SolverType

UNROLL_MAX = 8  # above this many solver iterations the loop is kept (unrolling would bloat the program)


def _masked(go, new, old):
  return jax.tree.map(lambda n, o: jnp.where(go, n, o), new, old)


def _while_loop_unrolled(cond_fun, body_fun, init_val, max_iter):
  """mjx_solver._while_loop_scan (a scan of max_iter turns, each `body if cond else no-op`) as
  max_iter masked turns: under vmap the scan's cond is a select of both branches, as here."""
  val, go = init_val, cond_fun(init_val)
  for _ in range(max_iter):
    val = _masked(go, body_fun(val), val)
    go = go & cond_fun(val)
  return val


_SWAP = threading.Lock()  # one trace at a time swaps MJX's loop (the sweep traces in threads)


@contextlib.contextmanager
def _line_search_unrolled():
  """While tracing, MJX's line search (mjx_solver._linesearch, which calls the module's
  _while_loop_scan) runs its turns unrolled. Trace-time only: the traced program is unchanged
  otherwise, and the module is restored on exit. A lock keeps a second thread's trace from
  restoring the loop in the middle of this one."""
  with _SWAP:
    scan_loop = mjx_solver._while_loop_scan
    mjx_solver._while_loop_scan = _while_loop_unrolled
    try:
      yield
    finally:
      mjx_solver._while_loop_scan = scan_loop


def solve(m: mjx.Model, d: mjx.Data) -> mjx.Data:
  """mjx_solver.solve with its iteration loop unrolled into opt.iterations masked turns, and
  each line search into opt.ls_iterations masked turns."""
  iters = int(m.opt.iterations)
  if iters > UNROLL_MAX or iters == 1:  # MJX's own (it has no loop at one iteration)
    return mjx_solver.solve(m, d)

  def cond(ctx):  # mjx_solver.solve's loop condition
    improvement = mjx_solver._rescale(m, d, ctx.prev_cost - ctx.cost)
    gradient = mjx_solver._rescale(m, d, mjx_math.norm(ctx.grad))
    done = (ctx.solver_niter >= iters) | (improvement < m.opt.tolerance) | (gradient < m.opt.tolerance)
    return ~done

  def body(ctx):  # mjx_solver.solve's loop body
    ctx = mjx_solver._linesearch(m, d, ctx)
    prev_grad, prev_mgrad = ctx.grad, ctx.Mgrad
    ctx = mjx_solver._update_constraint(m, d, ctx)
    ctx = mjx_solver._update_gradient(m, d, ctx)
    if m.opt.solver == SolverType.NEWTON:
      search = -ctx.Mgrad
    else:  # Polak-Ribiere
      beta = jnp.dot(ctx.grad, ctx.Mgrad - prev_mgrad)
      beta = jnp.maximum(0, beta / jnp.maximum(mjx_solver.mujoco.mjMINVAL, jnp.dot(prev_grad, prev_mgrad)))
      search = -ctx.Mgrad + beta * ctx.search
    return ctx.replace(search=search, solver_niter=ctx.solver_niter + 1)

  qacc = d.qacc_smooth
  if not m.opt.disableflags & mjx_solver.DisableBit.WARMSTART:  # warm start, as MJX does
    warm = mjx_solver.Context.create(m, d.replace(qacc=d.qacc_warmstart), grad=False)
    smooth = mjx_solver.Context.create(m, d.replace(qacc=d.qacc_smooth), grad=False)
    qacc = jnp.where(warm.cost < smooth.cost, d.qacc_warmstart, d.qacc_smooth)
  d = d.replace(qacc=qacc)
  ctx = mjx_solver.Context.create(m, d)
  with _line_search_unrolled():
    for _ in range(iters):
      ctx = _masked(cond(ctx), body(ctx), ctx)
  return d.tree_replace({"qfrc_constraint": ctx.qfrc_constraint, "qacc": ctx.qacc, "_impl.efc_force": ctx.efc_force})


def forward(m: mjx.Model, d: mjx.Data) -> mjx.Data:
  """mjx.forward (JAX implementation) with `solve`."""
  d = mjx_forward.fwd_position(m, d)
  d = mjx_sensor.sensor_pos(m, d)
  d = mjx_forward.fwd_velocity(m, d)
  d = mjx_sensor.sensor_vel(m, d)
  d = mjx_forward.fwd_actuation(m, d)
  d = mjx_forward.fwd_acceleration(m, d)
  if d._impl.efc_J.size == 0:
    return d.replace(qacc=d.qacc_smooth)
  d = solve(m, d)
  return mjx_sensor.sensor_acc(m, d)


def step(m: mjx.Model, d: mjx.Data) -> mjx.Data:
  """mjx.step (JAX implementation, Euler integrator) with `solve`."""
  if m.opt.integrator != IntegratorType.EULER:
    raise NotImplementedError(f"physics.step integrates with Euler only, not {m.opt.integrator}")
  return mjx_forward.euler(m, forward(m, d))
