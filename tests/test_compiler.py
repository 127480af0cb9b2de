"""The compiler under the controller: a canary for jaxlib 0.10.2's XLA:CPU miscompile, and the
controller vmapped over many lanes against the same lanes in small batches (docs/numerics.md).

jaxlib 0.10.2 fused a sum inside a sum into one YNNPACK fusion that, vmapped over more than 326
lanes with an unbatched operand, gave lanes 327 and up the inner sums of lane b mod 327. mjxwalk
guards against it in two ways: `mjxwalk.base.xla_guard` turns YNNPACK fusions off before the CPU backend
starts on that jaxlib, and `dmp.forcing` is written without the nested sum. The canary checks the
first (it fails on a broken compiler that the guard missed), the lanes tests the whole controller.
"""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from mjxwalk.base import xla_guard
from mjxwalk.core import controller, dmp
from mjxwalk.robot import gait

# The float32 rounding of sums of 25-50 products of O(1) numbers: a few ulps of the result's size.
ROUNDING = 1e-5


@pytest.mark.parametrize("lanes", [327, 328, 768, 1024])
def test_canary_nested_sum_with_a_shared_operand_is_right_in_every_lane(lanes):
  """The minimal case of the miscompile, against numpy: sum_n p (sum_k w v) with w shared by all
  lanes. Broken jaxlib 0.10.2 (YNNPACK fusions on) is right at 327 lanes and wrong from lane 327 on
  at 328 and more; a right compiler, or the guard, is right in every lane."""
  rng = np.random.default_rng(lanes)
  p = rng.normal(size=(lanes, 4, 25)).astype(np.float32)
  v = rng.normal(size=(lanes, 4, 2)).astype(np.float32)
  w = rng.normal(size=(4, 25, 2)).astype(np.float32)
  got = np.asarray(jax.jit(lambda p, v, w: jnp.sum(p * jnp.sum(w * v[:, :, None, :], -1), -1))(p, v, w))
  want = np.einsum("bkn,bkn->bk", p.astype(np.float64), np.einsum("knj,bkj->bkn", w, v.astype(np.float64)))
  wrong = np.flatnonzero(np.abs(got - want).max(-1) > 1e-3 * (1 + np.abs(want).max()))
  assert wrong.size == 0, f"{wrong.size} of {lanes} lanes wrong, from lane {wrong[0]}: {xla_guard.describe()}"


def test_the_guard_knows_the_bad_release():
  """The guard's rule, as a table: the flag for jaxlib 0.10.2 only (another jaxlib may not know the
  flag, and XLA refuses unknown flags), never twice, and never over the user's own setting."""
  flag = xla_guard.YNN_OFF
  assert xla_guard.guarded_flags("0.10.2", "") == flag
  assert xla_guard.guarded_flags("0.10.2", "--xla_force_host_platform_device_count=2") == (
    f"--xla_force_host_platform_device_count=2 {flag}"
  )
  assert xla_guard.guarded_flags("0.10.2", flag) == flag
  users = "--xla_cpu_experimental_ynn_fusion_type=dot"
  assert xla_guard.guarded_flags("0.10.2", users) == users
  for fine in ("0.10.1", "0.11.2", "0.10.0"):
    assert xla_guard.guarded_flags(fine, "--a") == "--a"


def _lanes_and_sensors(p, n, seed=0):
  """n controller states at spread phases and n sensor readings about them (angles +-0.3 rad,
  rates +-2 rad/s, random foot switches, times 0-5 s): one shared parameter set, n lanes."""
  rng = np.random.default_rng(seed)
  phases = jnp.asarray(rng.uniform(0, 2 * np.pi, n), jnp.float32)
  states = jax.vmap(lambda ph: controller.init_state(p, ph))(phases)
  j = states.q_des.shape[1]
  sensors = controller.Sensors(
    time=jnp.asarray(rng.uniform(0, 5, n), jnp.float32),
    q=states.q_des + jnp.asarray(rng.uniform(-0.3, 0.3, (n, j)), jnp.float32),
    dq=jnp.asarray(rng.uniform(-2, 2, (n, j)), jnp.float32),
    contact=jnp.asarray(rng.random((n, 2)) < 0.5),
    pitch=jnp.asarray(rng.uniform(-0.1, 0.1, n), jnp.float32),
    pitch_rate=jnp.asarray(rng.uniform(-1, 1, n), jnp.float32),
  )
  return states, sensors


def _ticks(p, states, sensors, ticks=3):
  """`ticks` controller ticks of every lane, the sensors held: (the states' leaves, torques)."""

  def run(s, z):
    def body(s, _):
      s, tau = controller.controller_step(p, s, z)
      return s, tau

    return jax.lax.scan(body, s, None, length=ticks)

  s, tau = jax.jit(jax.vmap(run, in_axes=(0, 0)))(states, sensors)
  return jax.tree.leaves(s), np.asarray(tau)


def test_the_controller_over_1024_lanes_matches_the_same_lanes_64_at_a_time():
  """The shipped controller (DMPs, CPG with reset, PD, posture off) vmapped over 1,024 lanes with
  one shared parameter set, 3 ticks, against the same lanes run 64 at a time: equal to float
  rounding in every lane (the miscompile put lanes 327+ off by O(1) in the DMP forcing)."""
  p = gait.default_params()
  states, sensors = _lanes_and_sensors(p, 1024)
  big_s, big_tau = _ticks(p, states, sensors)
  for lo in range(0, 1024, 64):
    part = jax.tree.map(lambda a: a[lo : lo + 64], (states, sensors))
    small_s, small_tau = _ticks(p, *part)
    np.testing.assert_allclose(big_tau[lo : lo + 64], small_tau, rtol=ROUNDING, atol=ROUNDING * p.tau_max.max())
    for a, b in zip(big_s, small_s):
      a, b = np.asarray(a)[lo : lo + 64], np.asarray(b)
      if a.dtype.kind == "f":
        np.testing.assert_allclose(a, b, rtol=ROUNDING, atol=ROUNDING)
      else:
        np.testing.assert_array_equal(a, b)


def test_forcing_is_equation_5_in_every_lane():
  """dmp.forcing against Eq. (5) in float64 numpy, vmapped over 1,024 lanes with shared weights."""
  w = gait.default_params().dmp
  rng = np.random.default_rng(1)
  j = w.y_m.shape[0]
  phi = rng.uniform(-10, 10, (1024, j)).astype(np.float32)
  r = rng.uniform(0.5, 1.5, (1024, j)).astype(np.float32)
  got = np.asarray(jax.jit(jax.vmap(lambda ph, rr: dmp.forcing(w, ph, rr)))(phi, r))
  c, h, W = (np.asarray(a, np.float64) for a in (w.c, w.h, w.w))
  psi = np.exp(-h * (np.mod(phi.astype(np.float64), 2 * np.pi)[..., None] - c) ** 2)  # (B, J, N)
  v = np.stack([r * np.cos(phi), r * np.sin(phi)], -1).astype(np.float64)  # (B, J, 2)
  want = np.einsum("bjn,jnk,bjk->bj", psi, W, v) / psi.sum(-1)
  np.testing.assert_allclose(got, want, rtol=1e-4, atol=1e-4 * np.abs(W).max())
