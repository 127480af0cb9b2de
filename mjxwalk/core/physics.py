"""MJX's step with its constraint solver's loops unrolled and its small dense factorizations
written out: the same arithmetic, no loop, no library call.

`mjx.step` (MuJoCo MJX 3.17, JAX implementation) runs its Newton/CG solver in a
`lax.while_loop` that stops once every case of the batch has converged or `opt.iterations` is
reached, and each iteration's line search in a `lax.scan` of `opt.ls_iterations` turns whose
body is a `lax.cond` (under vmap, a select of both branches). Under vmap each loop is one loop
for the whole batch, and on a GPU each of its turns is a round trip to the host (the loop's
predicate or counter is read there before the next turn is launched), so with the few
iterations a sweep uses the loops cost more than their arithmetic. `solve` unrolls both into
masked turns: a case whose loop condition is false keeps its context, exactly as inside the
vmapped loops, so the result is the same (to float reassociation) for every case; only the
loops are gone. Either may be kept as a loop instead (`Loops`), which compiles sooner. `step` is
`mjx.step` with this solver: the same stages of mujoco.mjx._src.forward, in the same order.

A step also factors and solves with the joint-space inertia (and the Newton solver's Hessian)
five times: MJX calls jax.scipy.linalg.cho_factor / cho_solve, library calls (LAPACK on a CPU,
cuSOLVER and cuBLAS on a GPU) batched over 7x7 matrices, which XLA cannot fuse with anything.
With linalg="inline" a dense model of at most DENSE_MAX dofs has them written out as elementwise
arithmetic on the matrix entries instead (`cho_factor`, `cho_solve`: the same Cholesky in
another rounding order), which XLA fuses with what surrounds it. linalg="mjx" (the default) keeps
MJX's calls.

`step` is a plain function, as `mjx.step` is: the sweep's programs trace it inside their loops,
already batched (a vmap in the loop's body), in one pass. Jitted on its own and called under
vmap, its trace would be batched in a second pass, and tracing MJX's step is seconds of Python
(docs/performance.md has the measurements).

MJX's private solver pieces are used as they are; mujoco-mjx is pinned (pyproject.toml), and
tests/test_physics.py checks `step` against `mjx.step` and MuJoCo C.
"""

import contextlib
import threading
from typing import NamedTuple

import jax
import jax.numpy as jnp
from mujoco import mjx
from mujoco.mjx._src import collision_driver as mjx_collision
from mujoco.mjx._src import constraint as mjx_constraint
from mujoco.mjx._src import forward as mjx_forward
from mujoco.mjx._src import math as mjx_math
from mujoco.mjx._src import sensor as mjx_sensor
from mujoco.mjx._src import smooth as mjx_smooth
from mujoco.mjx._src import solver as mjx_solver
from mujoco.mjx._src import support as mjx_support
from mujoco.mjx._src.types import ConeType, DisableBit, IntegratorType, SolverType

UNROLL_MAX = 8  # above this many solver iterations the loop is kept (unrolling would bloat the program)
DENSE_MAX = 16  # dense factorizations up to this many dofs are written out (O(nv^3) ops in the program)
LINALG = ("mjx", "inline")  # physics.step's linalg: MJX's cho_factor / cho_solve, or written out
LOOP = ("unrolled", "scan")  # how physics.step compiles each of the solver's loops: its turns written out, or a loop


class Loops(NamedTuple):
  """How `solve` compiles the constraint solver's two loops, each one of LOOP: "unrolled" (its
  turns written out as masked copies: no loop left) or "scan" (kept as a loop, one copy of its
  body in the program: it compiles sooner and, on a GPU, each turn is a round trip to the host).
  iterations: the solver's iteration loop; line_search: each iteration's line search (MJX's scan).
  The same arithmetic either way."""

  iterations: str = "unrolled"
  line_search: str = "unrolled"


UNROLLED = Loops()  # no loop left: the fastest program to run


def resolve_linalg(linalg: str, platform: str = None) -> str:
  """A LINALG value for linalg, "auto" or one of LINALG (kept). "auto" is written out ("inline")
  on a GPU, where the kernel runs faster with it, MJX's own elsewhere (on the CPU the two run at
  the same speed; docs/performance.md). platform: a JAX platform name, default JAX's default
  backend."""
  if linalg != "auto":
    return linalg
  return "inline" if (platform or jax.default_backend()) == "gpu" else "mjx"


def cho_factor(a: jax.Array) -> jax.Array:
  """The upper Cholesky factor u of a symmetric positive definite (n, n) matrix, a = u^T u, as
  jax.scipy.linalg.cho_factor(a)[0] (zeros below the diagonal), in elementwise ops on its entries."""
  n = a.shape[-1]
  u = [[None] * n for _ in range(n)]
  for j in range(n):
    s = a[j, j] - sum(u[k][j] * u[k][j] for k in range(j))
    inv = jax.lax.rsqrt(s)  # one reciprocal a row: a divide with many users would end a fusion each time
    u[j][j] = s * inv
    for i in range(j + 1, n):
      u[j][i] = (a[j, i] - sum(u[k][j] * u[k][i] for k in range(j))) * inv
  zero = jnp.zeros_like(a[0, 0])
  return jnp.stack([jnp.stack([u[j][i] if i >= j else zero for i in range(n)]) for j in range(n)])


def cho_solve(u: jax.Array, b: jax.Array) -> jax.Array:
  """x with u^T u x = b for the upper factor u of cho_factor, as jax.scipy.linalg.cho_solve((u,
  False), b) for a vector b: forward substitution with u^T, then back substitution with u."""
  n = b.shape[-1]
  r = 1.0 / jnp.diagonal(u)
  y = []
  for i in range(n):
    y.append((b[i] - sum(u[k, i] * y[k] for k in range(i))) * r[i])
  x = [None] * n
  for i in reversed(range(n)):
    x[i] = (y[i] - sum(u[i, k] * x[k] for k in range(i + 1, n))) * r[i]
  return jnp.stack(x)


def _written_out(m: mjx.Model, linalg: str) -> bool:
  """Whether the step's factorizations are cho_factor / cho_solve here, else MJX's own."""
  if linalg not in LINALG:
    raise ValueError(f"physics linalg={linalg!r} is not allowed; allowed: {', '.join(LINALG)}")
  return linalg == "inline" and not mjx_support.is_sparse(m) and m.nv <= DENSE_MAX


def factor_m(m: mjx.Model, d: mjx.Data, linalg: str = "mjx") -> mjx.Data:
  """mjx smooth.factor_m (qLD: the upper factor of M, for a dense model)."""
  if not _written_out(m, linalg):
    return mjx_smooth.factor_m(m, d)
  return d.tree_replace({"_impl.qLD": cho_factor(d._impl.M)})


def solve_m(m: mjx.Model, d: mjx.Data, x: jax.Array, linalg: str = "mjx") -> jax.Array:
  """mjx smooth.solve_m: inv(M) x with the factor of factor_m."""
  if not _written_out(m, linalg):
    return mjx_smooth.solve_m(m, d, x)
  return cho_solve(d._impl.qLD, x)


def _update_gradient(m: mjx.Model, d: mjx.Data, ctx, linalg: str):
  """mjx_solver._update_gradient, with cho_factor / cho_solve for the Newton step (pyramidal
  cones; elliptic ones are MJX's), and the Hessian's J^T D J as a sum of products."""
  if not _written_out(m, linalg) or (m.opt.solver == SolverType.NEWTON and m.opt.cone != ConeType.PYRAMIDAL):
    return mjx_solver._update_gradient(m, d, ctx)
  grad = ctx.Ma - d.qfrc_smooth - ctx.qfrc_constraint
  if m.opt.solver == SolverType.CG:
    return ctx.replace(grad=grad, Mgrad=solve_m(m, d, grad, linalg))
  j = d._impl.efc_J
  h = d._impl.M + jnp.sum((j * (d._impl.efc_D * ctx.active)[:, None])[:, :, None] * j[:, None, :], axis=0)
  h = (h + h.T) * 0.5  # as MJX does, for the Cholesky
  return ctx.replace(grad=grad, Mgrad=cho_solve(cho_factor(h), grad))


def check_loops(loops):
  """Raises ValueError unless loops is a Loops (or a pair) of LOOP values, naming the field."""
  if not (isinstance(loops, tuple) and len(loops) == len(Loops._fields)):
    raise ValueError(
      f"physics loops={loops!r} is not allowed; allowed: Loops(iterations, line_search), each one of {', '.join(LOOP)}"
    )
  for name, how in zip(Loops._fields, loops):
    if how not in LOOP:
      raise ValueError(f"physics loops.{name}={how!r} is not allowed; allowed: {', '.join(LOOP)}")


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


def solve(m: mjx.Model, d: mjx.Data, linalg: str = "mjx", loops: Loops = UNROLLED) -> mjx.Data:
  """mjx_solver.solve with its iteration loop as opt.iterations masked turns, and each line
  search as opt.ls_iterations masked turns, each written out or kept as a loop as `loops` says
  (Loops). A loop kept compiles sooner and runs slower than its turns written out (on a GPU, a
  cold Fig. 3 breaks even: docs/performance.md). A masked turn of a case whose loop has ended
  keeps its context, as the vmapped loops do."""
  check_loops(loops)
  iters = int(m.opt.iterations)
  # MJX's own above UNROLL_MAX, and at one iteration (no loop to unroll) unless its Newton step's
  # factorization is to be written out (MJX's would call cuSOLVER again)
  if iters > UNROLL_MAX or (iters == 1 and not _written_out(m, linalg)):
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
    ctx = _update_gradient(m, d, ctx, linalg)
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
  ctx = _update_gradient(m, d, mjx_solver.Context.create(m, d, grad=False), linalg)  # Context.create(m, d)
  ctx = ctx.replace(search=-ctx.Mgrad)
  turn = lambda ctx: _masked(cond(ctx), body(ctx), ctx)
  with _line_search_unrolled() if loops.line_search == "unrolled" else contextlib.nullcontext():
    if loops.iterations == "scan":  # traced here, inside the `with`
      ctx = jax.lax.scan(lambda ctx, _: (turn(ctx), None), ctx, None, length=iters)[0]
    else:
      for _ in range(iters):
        ctx = turn(ctx)
  return d.tree_replace({"qfrc_constraint": ctx.qfrc_constraint, "qacc": ctx.qacc, "_impl.efc_force": ctx.efc_force})


def fwd_position(m: mjx.Model, d: mjx.Data, linalg: str = "mjx") -> mjx.Data:
  """mjx forward.fwd_position with `factor_m`."""
  d = mjx_smooth.kinematics(m, d)
  d = mjx_smooth.com_pos(m, d)
  d = mjx_smooth.camlight(m, d)
  d = mjx_smooth.tendon(m, d)
  d = mjx_smooth.crb(m, d)
  d = mjx_smooth.tendon_armature(m, d)
  d = factor_m(m, d, linalg)
  d = mjx_collision.collision(m, d)
  d = mjx_constraint.make_constraint(m, d)
  return mjx_smooth.transmission(m, d)


def fwd_acceleration(m: mjx.Model, d: mjx.Data, linalg: str = "mjx") -> mjx.Data:
  """mjx forward.fwd_acceleration with `solve_m`."""
  qfrc_applied = d.qfrc_applied + mjx_support.xfrc_accumulate(m, d)
  qfrc_smooth = d.qfrc_passive - d.qfrc_bias + d.qfrc_actuator + qfrc_applied
  return d.replace(qfrc_smooth=qfrc_smooth, qacc_smooth=solve_m(m, d, qfrc_smooth, linalg))


def euler(m: mjx.Model, d: mjx.Data, linalg: str = "mjx") -> mjx.Data:
  """mjx forward.euler (damping integrated implicitly) with `factor_m` and `solve_m`."""
  qacc = d.qacc
  if not m.opt.disableflags & DisableBit.EULERDAMP:
    if mjx_support.is_sparse(m):
      diag_adr = m.M_rowadr + m.M_rownnz - 1
      mh = d._impl.M.at[diag_adr].add(m.opt.timestep * m.dof_damping)
    else:
      mh = d._impl.M + jnp.diag(m.opt.timestep * m.dof_damping)
    dh = factor_m(m, d.tree_replace({"_impl.M": mh}), linalg)
    qacc = solve_m(m, dh, d.qfrc_smooth + d.qfrc_constraint, linalg)
  return mjx_forward._advance(m, d, d.act_dot, qacc)


def forward(m: mjx.Model, d: mjx.Data, linalg: str = "mjx", loops: Loops = UNROLLED) -> mjx.Data:
  """mjx.forward (JAX implementation) with `solve`, `fwd_position` and `fwd_acceleration`."""
  d = fwd_position(m, d, linalg)
  d = mjx_sensor.sensor_pos(m, d)
  d = mjx_forward.fwd_velocity(m, d)
  d = mjx_sensor.sensor_vel(m, d)
  d = mjx_forward.fwd_actuation(m, d)
  d = fwd_acceleration(m, d, linalg)
  if d._impl.efc_J.size == 0:
    return d.replace(qacc=d.qacc_smooth)
  d = solve(m, d, linalg, loops)
  return mjx_sensor.sensor_acc(m, d)


def step(m: mjx.Model, d: mjx.Data, linalg: str = "mjx", loops: Loops = UNROLLED) -> mjx.Data:
  """mjx.step (JAX implementation, Euler integrator) with `solve`; linalg: LINALG; loops: Loops."""
  if m.opt.integrator != IntegratorType.EULER:
    raise NotImplementedError(f"physics.step integrates with Euler only, not {m.opt.integrator}")
  return euler(m, forward(m, d, linalg, loops), linalg)
