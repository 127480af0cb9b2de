"""The central pattern generator (paper Sec. III-B, Eqs. (1), (2), (9)-(14)).

A reference oscillator phi_ref is reset at each heel strike (Eq. 11/14) and adapts its frequency
(Eqs. 12-13). Four limb oscillators phi_i (joint order of `mjxwalk.biped.JOINTS`) are coupled to
each other by Eq. (9) with C of Eq. (10), and continuously to phi_ref so that phi_1 = phi_2 = phi_ref
and phi_3 = phi_4 = phi_ref + pi; they never jump. The reset is a mask, never a branch.
"""

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk._pytree import pytree_dataclass
from mjxwalk.constants import TWO_PI

# Eq. (10): links of a leg in phase, legs out of phase.
COUPLING = np.array([[0, 1, -1, -1], [1, 0, -1, -1], [-1, -1, 0, 1], [-1, -1, 1, 0]], np.float32)
LIMB_OFFSET = np.array([0.0, 0.0, np.pi, np.pi], np.float32)  # desired phi_i - phi_ref
STRIKE_PHASE = np.array([0.0, np.pi], np.float32)  # phi_robot at left / right heel strike
PRC_KNOTS = 8  # knots of the designed phase-resetting curve g, evenly over the phase error [-pi, pi)


@pytree_dataclass
class CPGParams:
  """CPG parameters; every field is a leaf a sweep may vary.

  omega0: initial frequency, rad/s; K0: adaptation gain of K = K0 / n**anneal (Eq. 12);
  anneal: 1 = the paper's K0/n, 0 = constant K; alpha: reset offset, rad (Eq. 14; 0 = Eq. 11);
  reset: 1 = phase reset on, 0 = off; reset_until: s, reset disabled from this time on;
  kappa: inter-limb coupling gain of Eq. (9), 1/s; kappa_ref: limb-to-reference gain, 1/s;
  mu: amplitude gain of Eq. (2); r0: (4,) amplitudes; min_air: s a sole must be off the ground
  before its touchdown counts as a heel strike; C: (4, 4) coupling matrix of Eq. (10);
  prc_gain, prc_curve: (PRC_KNOTS,) the phase-resetting curve g of `reset_curve` (both 0: the
  paper's reset; gain 1 and curve 0: no reset).
  """

  omega0: jax.Array
  K0: jax.Array
  anneal: jax.Array
  alpha: jax.Array
  reset: jax.Array
  reset_until: jax.Array
  kappa: jax.Array
  kappa_ref: jax.Array
  mu: jax.Array
  r0: jax.Array
  min_air: jax.Array
  C: jax.Array
  prc_gain: jax.Array
  prc_curve: jax.Array


# The scalar settings default_params starts from, as plain numbers (readable without starting JAX)
DEFAULTS = dict(omega0=5.71, K0=0.05, anneal=1.0, alpha=0.0, reset=1.0, kappa=2.0, kappa_ref=20.0, mu=1.0, min_air=0.1)


def default_params(**changes) -> CPGParams:
  """The paper's settings: omega0 = 5.71 rad/s and K0 = 0.05 of its experiment (Sec. V), alpha = 0
  of its simulation (Eq. 11: phi_ref reset to the demonstration's heel-strike phase; the robot's
  alpha = 0.8 of Eq. 14 is paper.CHOICE).

  A change `prc_c<k>` sets knot k of prc_curve (so that a sweep's scalar axes can name it)."""
  f = lambda x: jnp.asarray(x, float)
  p = CPGParams(
    **{k: f(v) for k, v in DEFAULTS.items()},
    reset_until=f(jnp.inf),
    r0=jnp.ones(4, float),
    C=jnp.asarray(COUPLING, float),
    prc_gain=f(0.0),
    prc_curve=jnp.zeros(PRC_KNOTS, float),
  )
  knots = {k: v for k, v in changes.items() if k.startswith("prc_c")}
  curve = p.prc_curve
  for k, v in knots.items():
    i = int(k[len("prc_c") :])
    if not 0 <= i < PRC_KNOTS:
      raise ValueError(f"{k}: the curve has knots prc_c0..prc_c{PRC_KNOTS - 1}")
    curve = curve.at[i].set(float(v))
  rest = {k: jnp.asarray(v, float) for k, v in changes.items() if k not in knots}
  return p.replace(prc_curve=curve, **rest)


@pytree_dataclass
class CPGState:
  """phi_ref: rad; omega_hat: rad/s; phi, omega, r: (4,) limb phases, frequencies, amplitudes;
  n: heel strikes so far; t_strike: time of the last strike, s (-inf before the first);
  last_leg: leg of the last strike (-1 before the first); contact: (2,) last foot switches;
  t_off: (2,) time each sole last left the ground, s; strike: (2,) heel strike at this tick."""

  phi_ref: jax.Array
  omega_hat: jax.Array
  phi: jax.Array
  omega: jax.Array
  r: jax.Array
  n: jax.Array
  t_strike: jax.Array
  last_leg: jax.Array
  contact: jax.Array
  t_off: jax.Array
  strike: jax.Array


def init_state(p: CPGParams, phi_ref, contact=(True, False)) -> CPGState:
  """Limbs at their desired phases, amplitudes at r0, no strike yet; `contact` is the start's."""
  f = float
  phi_ref = jnp.asarray(phi_ref, f)
  return CPGState(
    phi_ref=phi_ref,
    omega_hat=p.omega0,
    phi=jnp.mod(phi_ref + LIMB_OFFSET, TWO_PI),
    omega=jnp.full((4,), p.omega0, f),
    r=p.r0,
    n=jnp.int32(0),
    t_strike=jnp.asarray(-jnp.inf, f),
    last_leg=jnp.int32(-1),
    contact=jnp.asarray(contact, bool),
    t_off=jnp.zeros(2, f),
    strike=jnp.zeros(2, bool),
  )


def reset_curve(p: CPGParams, e):
  """g(e) = prc_gain e + the periodic piecewise-linear curve through prc_curve at the knots
  -pi + 2 pi k / PRC_KNOTS, for the phase error e in [-pi, pi) at a heel strike."""
  n = p.prc_curve.shape[-1]
  u = (e + jnp.pi) * (n / TWO_PI)
  i = jnp.floor(u)
  f = u - i
  i = i.astype(jnp.int32) % n
  return p.prc_gain * e + (1.0 - f) * p.prc_curve[i] + f * p.prc_curve[(i + 1) % n]


def heel_strikes(p: CPGParams, s: CPGState, contact, t):
  """(2,) bool: rising edge of each foot switch after at least min_air off the ground."""
  return contact & ~s.contact & (t - s.t_off >= p.min_air)


def cpg_step(p: CPGParams, s: CPGState, contact, t, dt) -> CPGState:
  """Advances the CPG by dt given the foot switches (2,) bool at time t.

  At a heel strike of leg l (left wins a tie): phi_ref := phi_robot(l) + alpha + g(e) (Eq. 14 for
  g = 0, if reset is on), e the phase error phi_ref - (phi_robot(l) + alpha) wrapped to [-pi, pi)
  and g the designed curve (`reset_curve`), omega_hat += K (pi / T - omega_hat) with T the time
  since the previous strike and
  K = K0 / n**anneal (Eqs. 12-13), and the limb frequencies take the new omega_hat.
  """
  strike = heel_strikes(p, s, contact, t)
  any_strike = strike[0] | strike[1]
  leg = jnp.where(strike[0], 0, 1)
  n = s.n + any_strike.astype(jnp.int32)

  # Eqs. (12)-(13): needs a previous strike to measure the stepping period.
  measured = any_strike & (s.n > 0)
  omega_meas = jnp.pi / jnp.where(measured, t - s.t_strike, 1.0)
  gain = p.K0 / jnp.maximum(n - 1, 1).astype(float) ** p.anneal
  omega_hat = jnp.where(measured, s.omega_hat + gain * (omega_meas - s.omega_hat), s.omega_hat)

  # Eq. (14): the reset is a jump of phi_ref, as a mask.
  do_reset = any_strike & (p.reset > 0.5) & (t < p.reset_until)
  phi_reset = jnp.asarray(STRIKE_PHASE)[leg] + p.alpha
  phi_on = jnp.mod(s.phi_ref + s.omega_hat * dt, TWO_PI)
  error = jnp.mod(phi_on - phi_reset + jnp.pi, TWO_PI) - jnp.pi
  phi_ref = jnp.where(do_reset, jnp.mod(phi_reset + reset_curve(p, error), TWO_PI), phi_on)

  # Limb oscillators: Eq. (9) plus continuous coupling to phi_ref; Eq. (2) for the amplitudes.
  omega = jnp.where(any_strike, omega_hat, s.omega)
  diff = s.phi[None, :] - s.phi[:, None]  # [i, j] = phi_j - phi_i
  dphi = omega + p.kappa * jnp.sum(p.C * jnp.sin(diff), axis=1) + p.kappa_ref * jnp.sin(s.phi_ref + LIMB_OFFSET - s.phi)
  dr = omega * p.mu * (p.r0 - s.r)
  t_off = jnp.where(~contact & s.contact, t, s.t_off)
  return CPGState(
    phi_ref=phi_ref,
    omega_hat=omega_hat,
    phi=jnp.mod(s.phi + dt * dphi, TWO_PI),
    omega=omega,
    r=s.r + dt * dr,
    n=n,
    t_strike=jnp.where(any_strike, t, s.t_strike),
    last_leg=jnp.where(any_strike, leg, s.last_leg),
    contact=contact,
    t_off=t_off,
    strike=strike,
  )
