"""CPG: Eq. (9)-(10) phase locking, the contact-triggered reset (Eq. 14) and Eqs. (12)-(13)."""

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.core import cpg

DT = 1e-3


def wrap(a):
  return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def run(p, s, contacts):
  """Steps the CPG over a (T, 2) contact sequence; returns the states stacked."""

  def body(s, k):
    s = cpg.cpg_step(p, s, contacts[k], k * DT, DT)
    return s, s

  _, ss = jax.lax.scan(body, s, jnp.arange(contacts.shape[0]))
  return jax.device_get(ss)


def gait_contacts(strikes, n):
  """(n, 2) foot switches: leg l on the ground from each of its strike times for 0.25 s."""
  c = np.zeros((n, 2), bool)
  for t, leg in strikes:
    k = int(round(t / DT))
    c[k : k + 250, leg] = True
  return jnp.asarray(c)


def test_coupling_converges_to_eq10_phase_differences():
  """Without phi_ref, Eq. (9) with C of Eq. (10) locks phi1 = phi2, phi3 = phi4, phi1 - phi3 = pi."""
  p = cpg.default_params(kappa_ref=0.0, kappa=2.0)
  rng = np.random.default_rng(0)
  for _ in range(3):
    s = cpg.init_state(p, 0.0).replace(phi=jnp.asarray(rng.uniform(0, 2 * np.pi, 4), jnp.float32))
    ss = run(p, s, jnp.zeros((8000, 2), bool))
    phi = ss.phi[-1]
    assert abs(wrap(phi[0] - phi[1])) < 1e-3 and abs(wrap(phi[2] - phi[3])) < 1e-3
    assert abs(abs(wrap(phi[0] - phi[2])) - np.pi) < 1e-3


def test_limbs_follow_reference_without_jumps():
  """Limbs lock to phi_ref + (0, 0, pi, pi) and stay continuous when phi_ref jumps."""
  p = cpg.default_params()
  s = cpg.init_state(p, 0.0).replace(phi=jnp.asarray([1.0, 2.0, 0.5, 3.0], jnp.float32))
  strikes = [(1.0, 0), (1.4, 1), (1.8, 0)]
  ss = run(p, s, gait_contacts(strikes, 2500))
  final = wrap(ss.phi[-1] - ss.phi_ref[-1] - cpg.LIMB_OFFSET)
  assert np.max(np.abs(final)) < 0.05
  step = np.abs(wrap(np.diff(ss.phi, axis=0)))
  assert step.max() < 0.05  # rad per ms: no jump, only fast catch-up
  ref_step = np.abs(wrap(np.diff(ss.phi_ref)))
  assert ref_step.max() > 0.2  # while phi_ref does jump


def test_reset_sets_phase_and_adapts_frequency():
  """At each strike phi_ref = phi_robot + alpha exactly; omega_hat follows Eq. (12) with K = K0 / n."""
  alpha, k0, omega0 = 0.8, 0.05, 5.71
  p = cpg.default_params(alpha=alpha, K0=k0, omega0=omega0)
  strikes = [(0.5, 0), (0.87, 1), (1.26, 0), (1.62, 1), (2.0, 0)]
  ss = run(p, cpg.init_state(p, 0.0, contact=(False, False)), gait_contacts(strikes, 2300))
  omega = omega0
  for n, (t, leg) in enumerate(strikes, 1):
    k = int(round(t / DT))
    assert bool(ss.strike[k, leg])
    assert ss.phi_ref[k] == np.float32((0.0 if leg == 0 else np.pi) + alpha)
    if n > 1:
      omega += (k0 / (n - 1)) * (np.pi / (t - strikes[n - 2][0]) - omega)
    np.testing.assert_allclose(ss.omega_hat[k], omega, rtol=1e-5)
    np.testing.assert_allclose(ss.omega[k], omega, rtol=1e-5)  # limb frequencies take it too
  assert int(ss.n[-1]) == len(strikes)


def test_constant_gain_without_annealing():
  p = cpg.default_params(K0=0.5, anneal=0.0)
  strikes = [(0.5, 0), (0.9, 1), (1.3, 0), (1.7, 1)]
  ss = run(p, cpg.init_state(p, 0.0, contact=(False, False)), gait_contacts(strikes, 1900))
  omega = 5.71
  for _ in range(3):
    omega += 0.5 * (np.pi / 0.4 - omega)
  np.testing.assert_allclose(ss.omega_hat[-1], omega, rtol=1e-4)


def test_no_reset_means_no_jump_but_still_adapts():
  p = cpg.default_params(reset=0.0)
  strikes = [(0.5, 0), (0.9, 1), (1.3, 0)]
  ss = run(p, cpg.init_state(p, 0.0, contact=(False, False)), gait_contacts(strikes, 1500))
  dphi = wrap(np.diff(ss.phi_ref))
  np.testing.assert_allclose(dphi, ss.omega_hat[:-1] * DT, atol=1e-5)
  assert ss.omega_hat[-1] > 5.71  # strikes every 0.4 s pull omega_hat towards pi / 0.4


def test_reset_until_switches_reset_off():
  p = cpg.default_params(reset_until=1.0, alpha=0.8)
  strikes = [(0.5, 0), (0.9, 1), (1.3, 0)]
  ss = run(p, cpg.init_state(p, 0.0, contact=(False, False)), gait_contacts(strikes, 1500))
  assert ss.phi_ref[900] == np.float32(np.pi + 0.8)
  assert abs(ss.phi_ref[1300] - np.float32(0.8)) > 0.1


def test_bounce_is_not_a_strike():
  """A touchdown less than min_air after lift-off (a bounce) does not count."""
  p = cpg.default_params()
  c = np.zeros((1000, 2), bool)
  c[100:300, 0] = True
  c[330:500, 0] = True  # 30 ms in the air: a bounce
  ss = run(p, cpg.init_state(p, 0.0, contact=(False, False)), jnp.asarray(c))
  assert int(ss.n[-1]) == 1


def test_designed_curve_spans_reset_and_no_reset():
  """phi_ref <- phi_strike + alpha + g(e): g = e (gain 1) runs as no reset does, a constant curve
  c resets to phi_strike + alpha + c, and a half gain lands halfway along the error."""
  strikes = [(0.5, 0), (0.87, 1), (1.26, 0)]
  contacts = gait_contacts(strikes, 1500)
  start = lambda p: cpg.init_state(p, 0.3, contact=(False, False))
  free = run(cpg.default_params(reset=0.0), start(cpg.default_params(reset=0.0)), contacts)
  p_one = cpg.default_params(prc_gain=1.0)
  np.testing.assert_allclose(wrap(run(p_one, start(p_one), contacts).phi_ref - free.phi_ref), 0.0, atol=2e-5)
  p_c = cpg.default_params(**{f"prc_c{k}": 0.25 for k in range(cpg.PRC_KNOTS)})
  ss = run(p_c, start(p_c), contacts)
  half = cpg.default_params(prc_gain=0.5)
  sh = run(half, start(half), contacts)
  for t, leg in strikes:
    k = int(round(t / DT))
    target = (0.0 if leg == 0 else np.pi) + float(p_c.alpha)
    np.testing.assert_allclose(wrap(ss.phi_ref[k] - target), 0.25, atol=1e-5)
    before = free.phi_ref[k] if k < 870 else sh.phi_ref[k - 1] + sh.omega_hat[k - 1] * DT
    np.testing.assert_allclose(wrap(sh.phi_ref[k] - target), 0.5 * wrap(before - target), atol=1e-4)


def test_reset_curve_interpolates_its_knots_periodically():
  knots = np.linspace(-np.pi, np.pi, cpg.PRC_KNOTS, endpoint=False)
  vals = np.arange(cpg.PRC_KNOTS, dtype=float) / 10
  p = cpg.default_params(**{f"prc_c{k}": v for k, v in enumerate(vals)})
  np.testing.assert_allclose(cpg.reset_curve(p, jnp.asarray(knots)), vals, atol=1e-6)
  mid = knots + np.pi / cpg.PRC_KNOTS
  np.testing.assert_allclose(cpg.reset_curve(p, jnp.asarray(mid)), (vals + np.roll(vals, -1)) / 2, atol=1e-6)
