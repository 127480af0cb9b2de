"""Rhythmic dynamical movement primitives (paper Sec. III-A, Eqs. (3)-(8)).

One primitive per joint, vectorised over J joints. The canonical system (phase phi and amplitude r,
Eqs. (1)-(2)) lives in `mjxwalk.core.cpg`; here the transformation system turns (phi, r, omega) into
the desired trajectory y, and learning fits the kernel weights to a demonstration.
"""

import jax
import jax.numpy as jnp

from mjxwalk.base._pytree import pytree_dataclass
from mjxwalk.base.constants import TWO_PI


@pytree_dataclass
class DMPParams:
  """Transformation-system parameters for J joints with N kernels each.

  w: (J, N, 2) local linear models w_k (Eq. 5); c: (N,) kernel centres, rad; h: (N,) widths;
  y_m: (J,) offsets, rad; alpha_z, beta_z: scalar gains of Eq. (3).
  """

  w: jax.Array
  c: jax.Array
  h: jax.Array
  y_m: jax.Array
  alpha_z: jax.Array
  beta_z: jax.Array


@pytree_dataclass
class DMPState:
  """y: (J,) output = desired angle, rad; z: (J,) scaled velocity state."""

  y: jax.Array
  z: jax.Array


def kernel_grid(n: int, width: float = 0.6):
  """(c, h): n centres evenly on [0, 2pi) and widths giving sigma = width * spacing."""
  c = jnp.arange(n) * (TWO_PI / n)
  sigma = width * TWO_PI / n
  return c, jnp.full((n,), 1.0 / (2.0 * sigma**2))


def kernels(phi, c, h):
  """Psi_k = exp(-h_k (mod(phi, 2pi) - c_k)^2), Eq. (6). phi: (...,) -> (..., N)."""
  return jnp.exp(-h * (jnp.mod(phi, TWO_PI)[..., None] - c) ** 2)


def amplitude_signal(phi, r):
  """v~ = [r cos phi, r sin phi], (..., 2)."""
  return jnp.stack([r * jnp.cos(phi), r * jnp.sin(phi)], axis=-1)


def forcing(p: DMPParams, phi, r):
  """f(v~, phi) of Eq. (5) for each joint. phi, r: (J,) -> (J,).

  Written as (sum_k Psi_k w_k) . v~ / sum_k Psi_k, one contraction over the kernels and then one
  over v~'s two components, rather than sum_k Psi_k (w_k . v~): the same f, and no sum inside a
  sum. jaxlib 0.10.2's XLA:CPU fused that nested sum into one YNNPACK fusion which, vmapped over
  more than 326 lanes with shared weights, gave lanes 327 and up the inner sums of lane b mod 327
  (docs/numerics.md; `tests/test_compiler.py` holds the minimal case as a canary)."""
  psi = kernels(phi, p.c, p.h)  # (J, N)
  v = amplitude_signal(phi, r)  # (J, 2)
  weighted = jnp.einsum("jn,jnk->jk", psi, p.w)  # (J, 2): sum_k Psi_k w_k, a dot rather than a fused reduce
  return jnp.sum(weighted * v, axis=-1) / jnp.sum(psi, axis=-1)


def velocity(p: DMPParams, s: DMPState, phi, r, omega):
  """dy/dt = omega (z + f), Eq. (4) with tau = 1/omega. All (J,)."""
  return omega * (s.z + forcing(p, phi, r))


def dmp_step(p: DMPParams, s: DMPState, phi, r, omega, dt):
  """One explicit Euler step of Eqs. (3)-(4). Returns (state, dy/dt at the start of the step)."""
  dy = velocity(p, s, phi, r, omega)
  dz = omega * p.alpha_z * (p.beta_z * (p.y_m - s.y) - s.z)
  return DMPState(y=s.y + dt * dy, z=s.z + dt * dz), dy


def init_state(p: DMPParams, phi, r, omega, dt, periods: int = 3):
  """A state on the primitive's limit cycle at phase phi: run `periods` cycles ending at phi."""
  n = int(round(TWO_PI / float(omega) / float(dt))) * periods  # omega, dt concrete: also under eval_shape
  phi0 = phi - n * omega * dt
  s0 = DMPState(y=p.y_m, z=jnp.zeros_like(p.y_m))

  def body(s, k):
    s, _ = dmp_step(p, s, phi0 + k * omega * dt, r, omega, dt)
    return s, None

  s, _ = jax.lax.scan(body, s0, jnp.arange(n))
  return s


# ---------------------------------------------------------------- learning from a demonstration


def demo_targets(y_demo, omega, dt, alpha_z, beta_z, y_m, periods: int = 8):
  """f_target of Eq. (7) for one period of a demonstration sampled every dt.

  y_demo: (T, J) one period (periodic, T samples); omega: rad/s of the demo. z_demo comes from
  integrating tau dz = alpha_z (beta_z (y_m - y_demo) - z) over `periods` cycles to its periodic
  solution. Returns (T, J).
  """
  dy = (jnp.roll(y_demo, -1, axis=0) - jnp.roll(y_demo, 1, axis=0)) / (2.0 * dt)

  def cycle(z, _):
    def sample(z, y):
      return z + dt * omega * alpha_z * (beta_z * (y_m - y) - z), z

    return jax.lax.scan(sample, z, y_demo)

  z_end, zs = jax.lax.scan(cycle, jnp.zeros_like(y_m), None, length=periods)
  z_demo = zs[-1]
  return dy / omega - z_demo


def learn_batch(phi, f_target, c, h, r=1.0, ridge: float = 1e-3):
  """Batch locally weighted regression for one joint: w_k minimises sum_t Psi_k (f - w_k.v)^2.

  phi: (T,) phases; f_target: (T,). `ridge` adds ridge * |w_k|^2, the prior that incremental
  learning starts from (P = I / ridge), so the two agree. Returns w: (N, 2).
  """
  psi = kernels(phi, c, h)  # (T, N)
  v = amplitude_signal(phi, r * jnp.ones_like(phi))  # (T, 2)
  a = jnp.einsum("tn,ti,tj->nij", psi, v, v) + ridge * jnp.eye(2)  # (N, 2, 2)
  b = jnp.einsum("tn,ti,t->ni", psi, v, f_target)  # (N, 2)
  return jnp.linalg.solve(a, b[..., None])[..., 0]


def learn_incremental(phi, f_target, c, h, r=1.0, lam: float = 1.0, p0: float = 1e3, passes: int = 1):
  """Incremental locally weighted regression for one joint, Eq. (8), forgetting factor lam.

  Starts from w = 0, P = p0 I and visits the samples (phi (T,), f_target (T,)) in order
  `passes` times. Returns w: (N, 2).
  """
  n = c.shape[0]
  w0 = jnp.zeros((n, 2))
  p_init = jnp.broadcast_to(p0 * jnp.eye(2), (n, 2, 2))

  def update(carry, sample):
    w, p = carry
    ph, f = sample
    psi = kernels(ph, c, h)  # (N,)
    v = amplitude_signal(ph, r)  # (2,)
    active = psi > 1e-12  # a kernel with no weight here leaves P and w unchanged
    pv = p @ v  # (N, 2)
    denom = lam / jnp.where(active, psi, 1.0) + pv @ v  # (N,)
    p_new = jnp.where(active[:, None, None], (p - pv[:, :, None] * pv[:, None, :] / denom[:, None, None]) / lam, p)
    e = f - w @ v  # (N,)
    w_new = jnp.where(active[:, None], w + (psi * e)[:, None] * (p_new @ v), w)
    return (w_new, p_new), None

  samples = (jnp.tile(phi, passes), jnp.tile(f_target, passes))
  (w, _), _ = jax.lax.scan(update, (w0, p_init), samples)
  return w


def fit(
  y_demo,
  omega,
  dt,
  n_kernels: int = 25,
  alpha_z: float = 25.0,
  beta_z: float = 6.25,
  phase0=0.0,
  method: str = "batch",
  lam: float = 1.0,
) -> DMPParams:
  """Learns DMPParams from one period of a demonstration y_demo (T, J) sampled every dt.

  Row k of joint j is taken at phase phase0[j] + omega k dt (phase0: scalar or (J,), the phase
  of each joint's own oscillator at row 0). method: "batch" or "incremental" (Eq. 8).
  """
  y_demo = jnp.asarray(y_demo, float)
  y_m = jnp.mean(y_demo, axis=0)
  f_target = demo_targets(y_demo, omega, dt, alpha_z, beta_z, y_m)
  phase0 = jnp.broadcast_to(jnp.asarray(phase0, float), y_m.shape)
  phi = jnp.mod(phase0[None, :] + omega * dt * jnp.arange(y_demo.shape[0])[:, None], TWO_PI)  # (T, J)
  c, h = kernel_grid(n_kernels)
  if method == "batch":
    one = lambda ph, f: learn_batch(ph, f, c, h)
  elif method == "incremental":
    one = lambda ph, f: learn_incremental(ph, f, c, h, lam=lam)
  else:
    raise ValueError(f"method must be 'batch' or 'incremental', got {method!r}")
  w = jax.vmap(one, in_axes=(1, 1))(phi, f_target)
  return DMPParams(w=w, c=c, h=h, y_m=y_m, alpha_z=jnp.asarray(alpha_z, float), beta_z=jnp.asarray(beta_z, float))
