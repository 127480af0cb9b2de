"""Rhythmic DMP: known solutions, the paper's scaling properties, and learning (Eqs. 3-8)."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from mjxwalk.core import cpg, dmp
from mjxwalk.robot import demo

DT = 1e-3


def run(p, phi0, r, omega, n, s=None):
  """Open-loop DMP outputs (n, J) with the phase advancing at omega from phi0."""
  s = dmp.init_state(p, phi0, r, omega, DT) if s is None else s

  def body(s, k):
    s2, _ = dmp.dmp_step(p, s, phi0 + k * omega * DT, r, omega, DT)
    return s2, s.y

  _, ys = jax.lax.scan(body, s, jnp.arange(n))
  return np.asarray(ys)


def synthetic_demo(omega):
  n = int(round(2 * np.pi / omega / DT))
  ph = omega * DT * np.arange(n)
  y = np.stack(
    [0.2 + 0.3 * np.cos(ph + 0.5), 0.1 + 0.3 * np.sin(ph / 2) ** 4, -0.1 + 0.2 * np.sin(ph), 0.3 * np.cos(2 * ph)], 1
  )
  return y, n


def test_zero_forcing_is_critically_damped_to_offset():
  """f = 0: y - y_m = (e0 + (de0 + lam e0) t) exp(-lam t), lam = omega alpha_z / 2 (beta_z = alpha_z / 4)."""
  c, h = dmp.kernel_grid(10)
  p = dmp.DMPParams(
    w=jnp.zeros((1, 10, 2)), c=c, h=h, y_m=jnp.array([0.3]), alpha_z=jnp.float32(25.0), beta_z=jnp.float32(6.25)
  )
  omega = 2.0
  s = dmp.DMPState(y=jnp.array([1.3]), z=jnp.array([0.0]))
  ys = run(p, jnp.zeros(1), jnp.ones(1), omega, 2000, s)[:, 0]
  lam = omega * 25.0 / 2
  t = DT * np.arange(2000)
  exact = 0.3 + (1.0 + lam * 1.0 * t) * np.exp(-lam * t)
  assert np.max(np.abs(ys - exact)) < 0.01  # explicit Euler at dt = 1 ms, lam dt = 0.025


def test_shipped_demo_is_reproduced():
  """The shipped weights reproduce the shipped demonstration: RMS < 0.002 rad hips, < 0.01 rad knees."""
  t, q = demo.read_csv(demo.data_path(demo.DEMO_CSV))
  rms = demo.reproduction_error(demo.load_weights(), t, q)
  assert rms[0] < 0.002 and rms[2] < 0.002
  assert rms[1] < 0.01 and rms[3] < 0.01


@pytest.mark.parametrize("method", ["batch", "incremental"])
def test_learning_reproduces_smooth_demo(method):
  omega = 2 * np.pi / 0.8
  y, n = synthetic_demo(omega)
  p = dmp.fit(y, omega, DT, method=method)
  ys = run(p, jnp.zeros(4), jnp.ones(4), omega, n)
  assert np.sqrt(np.mean((ys - y) ** 2)) < 0.003


def test_incremental_and_batch_agree():
  """Eq. (8) with lambda = 1 and P0 = 1e3 I equals batch LWR with ridge 1e-3."""
  omega = 2 * np.pi / 0.8
  y, _ = synthetic_demo(omega)
  wb = dmp.fit(y, omega, DT, method="batch").w
  wi = dmp.fit(y, omega, DT, method="incremental").w
  assert np.max(np.abs(wb - wi)) < 1e-3 * np.max(np.abs(wb))


def test_forgetting_factor_tracks_recent_data():
  """With lambda < 1, the incremental fit follows a changed target; with lambda = 1 it averages."""
  c, h = dmp.kernel_grid(8)
  phi = jnp.tile(jnp.linspace(0, 2 * np.pi, 400, endpoint=False), 6)
  f = jnp.where(jnp.arange(phi.size) < 1200, 1.0, 3.0) * jnp.cos(phi)
  v = dmp.amplitude_signal(phi[-400:], 1.0)
  pred = lambda w: jnp.sum(dmp.kernels(phi[-400:], c, h) * (v @ w.T), -1) / jnp.sum(dmp.kernels(phi[-400:], c, h), -1)
  late = pred(dmp.learn_incremental(phi, f, c, h, lam=0.995))
  avg = pred(dmp.learn_incremental(phi, f, c, h, lam=1.0))
  target = 3.0 * jnp.cos(phi[-400:])
  assert float(jnp.max(jnp.abs(late - target))) < 0.1
  assert float(jnp.max(jnp.abs(avg - 2.0 * jnp.cos(phi[-400:])))) < 0.1  # the mean of 1x and 3x


@pytest.fixture(scope="module")
def learned():
  omega = 2 * np.pi / 0.8
  y, n = synthetic_demo(omega)
  return dmp.fit(y, omega, DT), omega, n


def test_r0_scales_amplitude(learned):
  p, omega, n = learned
  base = run(p, jnp.zeros(4), jnp.ones(4), omega, n)
  double = run(p, jnp.zeros(4), 2 * jnp.ones(4), omega, n)
  y_m = np.asarray(p.y_m)
  assert np.allclose(double - y_m, 2 * (base - y_m), atol=1e-4)


def test_omega_scales_frequency(learned):
  p, omega, n = learned
  base = run(p, jnp.zeros(4), jnp.ones(4), omega, n)
  fast = run(p, jnp.zeros(4), jnp.ones(4), 2 * omega, n // 2)
  assert np.max(np.abs(fast - base[::2])) < 0.01  # same shape in half the time


def test_offset_shifts_output(learned):
  p, omega, n = learned
  base = run(p, jnp.zeros(4), jnp.ones(4), omega, n)
  shifted = run(p.replace(y_m=p.y_m + 0.25), jnp.zeros(4), jnp.ones(4), omega, n)
  assert np.allclose(shifted - base, 0.25, atol=1e-4)


def test_fit_rejects_unknown_method():
  with pytest.raises(ValueError, match="method"):
    dmp.fit(np.zeros((100, 4)), 6.0, DT, method="magic")


def test_kernels_wrap_phase():
  c, h = dmp.kernel_grid(25)
  assert np.allclose(dmp.kernels(jnp.float32(0.3), c, h), dmp.kernels(jnp.float32(0.3 + 2 * np.pi), c, h), atol=1e-5)


def test_limb_offsets_match_joint_order():
  assert list(cpg.LIMB_OFFSET) == [0.0, 0.0, np.float32(np.pi), np.float32(np.pi)]
