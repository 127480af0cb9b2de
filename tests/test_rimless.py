"""The return-map tools on a hybrid system with a known answer: a rimless wheel rolling down a
slope, stepped at 1 kHz with each impact found on a tick (as the biped's heel strikes are), and the
same wheel carrying an oscillator reset at each impact (the phase reset, Eq. 11, in one line).

The wheel: spokes of length L, 2 A between neighbours, on a slope GAMMA. The stance spoke is an
inverted pendulum (theta'' = G / L sin theta, theta from the vertical, forward positive); when it
reaches GAMMA + A the next spoke lands, theta jumps back by 2 A and the angular velocity is
multiplied by cos 2A (angular momentum about the new contact). Energy between impacts gives the
step-to-step map of the squared velocity, w+^2 -> cos^2(2A) (w+^2 + C): its multiplier, and that of
the velocity at any fixed angle of the stance, is cos^2(2A) (McGeer 1990; Coleman, Chatterjee and
Ruina 1997). An oscillator phase phi advancing at OMEGA0 and reset at each impact by
phi <- phi + K wrap(ALPHA - phi) adds the multiplier 1 - K (no reset: 1, the phase is neutral; the
paper's full reset: 0), whatever the coupling from the wheel's timing into the phase."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from mjxwalk.cycle import poincare

G, L, A, GAMMA, DT = 9.81, 1.0, 0.3, 0.08, 1e-3
OMEGA0, ALPHA = 2.0 * np.pi * 2.0, 0.5
KNOWN = np.cos(2 * A) ** 2  # 0.681
PERIODIC = np.array([False, True])


def wheel_step(c, k_reset):
  """One semi-implicit Euler tick of (theta, w, phi); an impact on the tick theta passes GAMMA + A."""
  theta, w, phi = c
  w = w + DT * G / L * jnp.sin(theta)
  theta = theta + DT * w
  phi = phi + DT * OMEGA0
  hit = theta >= GAMMA + A
  err = jnp.mod(ALPHA - phi + jnp.pi, 2 * jnp.pi) - jnp.pi
  return (
    jnp.where(hit, theta - 2 * A, theta),
    jnp.where(hit, w * jnp.cos(2 * A), w),
    jnp.where(hit, phi + k_reset * err, phi),
  )


@jax.jit
def _mid_stance(x, k_reset):
  return poincare.crossing_map(
    lambda c: wheel_step(c, k_reset),
    lambda c: c[0] - GAMMA,
    lambda c: jnp.stack([c[1], c[2]]),
    lambda t, x: (jnp.asarray(GAMMA, x.dtype), x[0], x[1]),
    None,
    5000,
    PERIODIC,
  )(x)


def mid_stance_map(k_reset):
  """The smooth section: theta rising through GAMMA (mid-stance), state (w, phi) interpolated;
  one compiled program for every gain."""
  return lambda x: _mid_stance(x, jnp.asarray(k_reset, x.dtype))


def fixed_point(P, x0, n=60):
  x = jnp.asarray(x0)
  for _ in range(n):
    y, _, found = P(x)
    assert bool(found)
    x = x + poincare.wrap(y - x, PERIODIC)
  return x


def fit(P, x, sigma, n_pairs=256, seed=0):
  scale = np.array([0.05, 0.05])
  _, ticks, _ = P(x)
  key = jax.random.PRNGKey(seed)
  A_, B_, ok = poincare.random_differences(P, x, scale, sigma, n_pairs, key, PERIODIC, float(ticks))
  assert ok.mean() > 0.9
  J, _ = poincare.fit_jacobian(A_[ok], B_[ok], scale)
  return J, poincare.r_squared(A_[ok], B_[ok], J, scale)


@pytest.mark.parametrize("k_reset", [0.0, 0.5, 1.0])
def test_mid_stance_section_recovers_the_wheels_and_the_resets_multipliers(k_reset):
  """On the smooth section the fit explains the map (R^2 >= 0.99 per component), the fixed point
  returns to itself to within the impact tick's jitter, and the multipliers are cos^2(2A) for the
  wheel (within 3 %: the impact found on a tick and Euler's O(DT) both bias it) and 1 - K for the
  phase (within 0.02). Measured: 256 pairs at sigma 2 (0.1 rad/s, 0.1 rad) give 0.670-0.687 for
  0.681 over three seeds and the three gains."""
  with jax.enable_x64(True):
    P = mid_stance_map(k_reset)
    x = fixed_point(P, jnp.asarray([1.2, 0.0]))
    y, _, _ = P(x)
    res = np.abs(np.asarray(poincare.wrap(y - x, PERIODIC)))
    assert res[0] < 5e-3  # about two ticks of the stance's deceleration (G / L sin(A - GAMMA) DT = 2.1e-3 each)
    if k_reset > 0:  # without reset the phase is neutral: it has no fixed point, only the wheel has
      assert res[1] < 4 * OMEGA0 * DT
    J, r2 = fit(P, x, sigma=2.0)
    assert r2.min() >= 0.99, r2
    ev = poincare.multipliers(J)
    wheel = ev[np.argmin(np.abs(ev - KNOWN))]
    phase = ev[np.argmin(np.abs(ev - (1 - k_reset)))]
    assert abs(wheel.real - KNOWN) < 0.03 * KNOWN and abs(wheel.imag) < 1e-3, ev
    assert abs(phase - (1 - k_reset)) < 0.02, ev


def test_impact_section_is_what_a_tick_counted_event_gives():
  """The section on the impact tick itself (the state just after the tick the spoke lands, as the
  biped's heel-strike section is): the angle after the impact carries the tick's overshoot, not the
  start, so that row of the map is jitter and its R^2 is near 0, while the velocity's multiplier is
  still cos^2(2A) (the wheel's impact is smooth in velocity). A fit's R^2 at an impact section has
  to be read per component: a low one there need not mean wrong multipliers, nor a high one right."""
  with jax.enable_x64(True):

    def step(c):
      return wheel_step(c, 1.0)

    def hit(old, new):
      return new[0] < old[0]  # theta jumped back: the impact was on this tick

    P = jax.jit(
      poincare.return_map(
        step, hit, lambda c: jnp.stack([c[0], c[1]]), lambda t, x: (x[0], x[1], jnp.asarray(ALPHA, x.dtype)), None, 5000
      )
    )
    x = jnp.asarray([GAMMA - A, 1.4])
    for _ in range(60):
      x, _, found = P(x)
      assert bool(found)
    scale = np.array([0.002, 0.05])
    _, ticks, _ = P(x)
    key, flat = jax.random.PRNGKey(0), np.zeros(2, bool)
    A_, B_, ok = poincare.random_differences(P, x, scale, 0.2, 48, key, flat, float(ticks))
    J, _ = poincare.fit_jacobian(A_[ok], B_[ok], scale)
    r2 = poincare.r_squared(A_[ok], B_[ok], J, scale)
    assert r2[0] < 0.2 and r2[1] > 0.99  # the angle after the impact: the overshoot, not a function of the start
    assert abs(J[1, 1] - KNOWN) < 0.03 * KNOWN  # the velocity's own multiplier


def test_the_leading_modes_decay_extrapolates_to_its_multiplier():
  """Starts off the fixed point in the wheel's velocity by 2-8 band units (32 draws each, paired
  with unshifted starts), iterated 8 strides and projected on the fitted J's left eigenvector of its
  leading multiplier: the coefficient shrinks by cos^2(2A) a stride within 3 % without turning, as
  does the rate extrapolated to zero amplitude; on a map x' = L x + B x^2, whose rate grows with the
  start, the extrapolation recovers L. Below about 1 band unit the impact's tick jitter (0.05 band
  units a stride, 15x in this projection) holds the coefficient up and the rate reads high (0.73
  at 0.5 units in a development run): the ladder's small end needs many more repeats."""
  with jax.enable_x64(True):
    P = mid_stance_map(0.5)
    x = fixed_point(P, jnp.asarray([1.2, 0.0]))
    J, _ = fit(P, x, sigma=2.0)
    lam, _, u = poincare.leading_mode(J)
    assert abs(lam - KNOWN) < 0.03 * KNOWN
    amps = [2.0, 4.0, 8.0]
    rows, zero = poincare.amplitude_ladder(
      P, x, [1.0, 0.0], amps, 8, 32, jax.random.PRNGKey(1), PERIODIC, [0.05] * 2, u
    )
    for rate, turn, used, runs, *_ in rows:
      assert runs == 32 and used.size >= 5 and abs(turn) < 0.1 and abs(rate - KNOWN) < 0.03 * KNOWN, rows
    assert abs(zero - KNOWN) < 0.03 * KNOWN, (zero, rows)
    # the stability command's wrapper: the same numbers from the same starts
    d = poincare.leading_mode_ladder(
      P, x, J, [True, True], [0.05] * 2, PERIODIC, amps, 8, 32, jax.random.PRNGKey(1), direction=[1.0, 0.0]
    )
    assert d["zero_amplitude_decay"] == zero and [r["rate"] for r in d["rows"]] == [r[0] for r in rows]
    assert d["leading_multiplier"] == [abs(lam), 0.0]
  L, B = 0.6, 0.05
  amps = [0.5, 1.0, 2.0]
  quad = [(L * a + B * a * a) / a for a in amps]  # the first stride's rate from a start of size a
  assert quad[-1] > L + 0.09 and poincare.zero_amplitude(amps, quad) == pytest.approx(L, abs=1e-9)


def test_the_ladder_leaves_out_runs_that_leave_the_cycle():
  """A linear map with multiplier 0.6 whose starts beyond 5 units "fall" (jump to 1000, still
  crossing the section, as a fallen biped crosses a clock's section): those runs and their pairs
  are left out, and the rungs that stay read 0.6."""

  def P(x):
    y = jnp.where(jnp.abs(x[0]) > 5.0, jnp.array([1000.0, 0.0]), 0.6 * x)
    return y, jnp.int32(100), jnp.bool_(True)

  with jax.enable_x64(True):
    u = np.array([1.0, 0.0])
    rows, _ = poincare.amplitude_ladder(
      P,
      jnp.zeros(2),
      [1.0, 0.0],
      [2.0, 4.0, 8.0],
      6,
      8,
      jax.random.PRNGKey(0),
      np.array([False, False]),
      np.ones(2),
      u,
      0.01,
    )
  (r2, *_), (r4, *_), (r8, _, used8, runs8, *_) = rows
  assert r2 == pytest.approx(0.6, abs=1e-6) and r4 == pytest.approx(0.6, abs=1e-6)
  assert runs8 == 0 and np.isnan(r8) and used8.size == 0
