"""The central pattern generator (paper Sec. III-B, Eqs. (1), (2), (9)-(14)).

A reference oscillator phi_ref is reset at each heel strike (Eq. 11/14) and adapts its frequency
(Eqs. 12-13). One limb oscillator phi_i per actuated joint (the joints leg by leg: the paper's four,
`mjxwalk.core.biped.JOINTS`) is coupled to the others by Eq. (9) with C of Eq. (10), and continuously to
phi_ref so that each leg's joints run at its leg's phase: phi_1 = phi_2 = phi_ref and phi_3 = phi_4 =
phi_ref + pi for the paper's two legs; they never jump. The reset is a mask, never a branch.

The layout (`legs`: joints per leg) is static: n legs strike at phases 2 pi l / n of the robot's
oscillator (0 and pi for a biped); Eq. (10) becomes C_ij = cos(theta_j - theta_i) between joints of
legs at phases theta, with the phase-bias term of `coupling_bias` where that is not +-1.
"""

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.base._pytree import pytree_dataclass, static_field
from mjxwalk.base.constants import TWO_PI

BIPED = (2, 2)  # the paper's layout: two legs of hip and knee


def _legs(legs) -> tuple:
  legs = tuple(int(n) for n in legs)
  if len(legs) < 2 or min(legs) < 1:
    raise ValueError(f"legs must give 1 or more joints for each of 2 or more legs, got {legs}")
  return legs


def strike_phase(legs=BIPED) -> np.ndarray:
  """(n legs,) phi_robot at each leg's heel strike: 2 pi l / n (0, pi for a biped)."""
  n = len(_legs(legs))
  return np.array([2.0 * np.pi * k / n for k in range(n)], np.float32)


def joint_leg(legs=BIPED) -> np.ndarray:
  """(joints,) the leg of each joint, joints leg by leg."""
  return np.repeat(np.arange(len(legs)), _legs(legs))


def limb_offset(legs=BIPED) -> np.ndarray:
  """(joints,) desired phi_i - phi_ref: the phase of the joint's leg."""
  return strike_phase(legs)[joint_leg(legs)]


def _delta(legs):
  n = len(_legs(legs))
  theta = (2.0 * np.pi * np.arange(n) / n)[joint_leg(legs)]  # in float64, so that sin(pi) rounds to 0
  return theta[None, :] - theta[:, None]  # [i, j] = theta_j - theta_i


def _clean(x):
  return np.where(np.abs(x) < 1e-9, 0.0, np.round(x, 12)).astype(np.float32)


def coupling(legs=BIPED) -> np.ndarray:
  """(joints, joints) C of Eq. (10), generalised: cos(theta_j - theta_i) off the diagonal (links of
  a leg in phase: 1; a biped's legs out of phase: -1), 0 on it."""
  c = _clean(np.cos(_delta(legs)))
  np.fill_diagonal(c, 0.0)
  return c


def coupling_bias(legs=BIPED) -> np.ndarray:
  """(joints, joints) S with kappa sum_j (C_ij sin(phi_j - phi_i) - S_ij cos(phi_j - phi_i)) =
  kappa sum_j sin(phi_j - phi_i - (theta_j - theta_i)) for C = coupling: sin(theta_j - theta_i),
  all 0 for a biped (legs in or out of phase), where Eq. (9) needs no bias."""
  s = _clean(np.sin(_delta(legs)))
  np.fill_diagonal(s, 0.0)
  return s


# The paper's biped (Eq. 10): links of a leg in phase, legs out of phase.
COUPLING = coupling()
LIMB_OFFSET = limb_offset()  # desired phi_i - phi_ref
STRIKE_PHASE = strike_phase()  # phi_robot at left / right heel strike
PRC_KNOTS = 8  # knots of the designed phase-resetting curve g, evenly over the phase error [-pi, pi)


@pytree_dataclass
class CPGParams:
  """CPG parameters; every field is a leaf a sweep may vary.

  omega0: initial frequency, rad/s; K0: adaptation gain of K = K0 / n**anneal (Eq. 12);
  anneal: 1 = the paper's K0/n, 0 = constant K; alpha: reset offset, rad (Eq. 14; 0 = Eq. 11);
  reset: 1 = phase reset on, 0 = off; reset_until: s, reset disabled from this time on;
  kappa: inter-limb coupling gain of Eq. (9), 1/s; kappa_ref: limb-to-reference gain, 1/s;
  mu: amplitude gain of Eq. (2); r0: (J,) amplitudes, one per joint; min_air: s a sole must be off
  the ground before its touchdown counts as a heel strike; C: (J, J) coupling matrix of Eq. (10);
  prc_gain, prc_curve: (PRC_KNOTS,) the phase-resetting curve g of `reset_curve` (both 0: the
  paper's reset; gain 1 and curve 0: no reset); legs (static): joints per leg, the layout.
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
  legs: tuple = static_field(BIPED)


# The scalar settings default_params starts from, as plain numbers (readable without starting JAX)
DEFAULTS = dict(omega0=5.71, K0=0.05, anneal=1.0, alpha=0.0, reset=1.0, kappa=2.0, kappa_ref=20.0, mu=1.0, min_air=0.1)


def default_params(legs=BIPED, **changes) -> CPGParams:
  """The paper's settings: omega0 = 5.71 rad/s and K0 = 0.05 of its experiment (Sec. V), alpha = 0
  of its simulation (Eq. 11: phi_ref reset to the demonstration's heel-strike phase; the robot's
  alpha = 0.8 of Eq. 14 is paper.CHOICE).

  legs: joints per leg (the layout; C from `coupling`). A change `prc_c<k>` sets knot k of
  prc_curve (so that a sweep's scalar axes can name it)."""
  legs = _legs(legs)
  f = lambda x: jnp.asarray(x, float)
  p = CPGParams(
    **{k: f(v) for k, v in DEFAULTS.items()},
    reset_until=f(jnp.inf),
    r0=jnp.ones(sum(legs), float),
    C=jnp.asarray(coupling(legs), float),
    prc_gain=f(0.0),
    prc_curve=jnp.zeros(PRC_KNOTS, float),
    legs=legs,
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
  """phi_ref: rad; omega_hat: rad/s; phi, omega, r: (J,) limb phases, frequencies, amplitudes;
  n: heel strikes so far; t_strike: time of the last strike, s (-inf before the first);
  last_leg: leg of the last strike (-1 before the first); contact: (L,) last foot switches, one
  per leg; t_off: (L,) time each sole last left the ground, s; strike: (L,) heel strike at this tick."""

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


def init_state(p: CPGParams, phi_ref, contact=None) -> CPGState:
  """Limbs at their desired phases, amplitudes at r0, no strike yet; `contact` is the start's
  (default: on the first leg's sole only)."""
  f = float
  n_legs = len(p.legs)
  if contact is None:
    contact = (True,) + (False,) * (n_legs - 1)
  phi_ref = jnp.asarray(phi_ref, f)
  return CPGState(
    phi_ref=phi_ref,
    omega_hat=p.omega0,
    phi=jnp.mod(phi_ref + limb_offset(p.legs), TWO_PI),
    omega=jnp.full((sum(p.legs),), p.omega0, f),
    r=p.r0,
    n=jnp.int32(0),
    t_strike=jnp.asarray(-jnp.inf, f),
    last_leg=jnp.int32(-1),
    contact=jnp.asarray(contact, bool),
    t_off=jnp.zeros(n_legs, f),
    strike=jnp.zeros(n_legs, bool),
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
  """(L,) bool: rising edge of each foot switch after at least min_air off the ground."""
  return contact & ~s.contact & (t - s.t_off >= p.min_air)


def cpg_step(p: CPGParams, s: CPGState, contact, t, dt) -> CPGState:
  """Advances the CPG by dt given the foot switches (L,) bool at time t.

  At a heel strike of leg l (the first leg wins a tie): phi_ref := phi_robot(l) + alpha + g(e) (Eq. 14 for
  g = 0, if reset is on), e the phase error phi_ref - (phi_robot(l) + alpha) wrapped to [-pi, pi)
  and g the designed curve (`reset_curve`), omega_hat += K (pi / T - omega_hat) with T the time
  since the previous strike and
  K = K0 / n**anneal (Eqs. 12-13), and the limb frequencies take the new omega_hat.
  """
  strike = heel_strikes(p, s, contact, t)
  any_strike = jnp.any(strike)
  leg = jnp.argmax(strike).astype(jnp.int32)
  n = s.n + any_strike.astype(jnp.int32)

  # Eqs. (12)-(13): needs a previous strike to measure the stepping period.
  measured = any_strike & (s.n > 0)
  omega_meas = jnp.pi / jnp.where(measured, t - s.t_strike, 1.0)
  gain = p.K0 / jnp.maximum(n - 1, 1).astype(float) ** p.anneal
  omega_hat = jnp.where(measured, s.omega_hat + gain * (omega_meas - s.omega_hat), s.omega_hat)

  # Eq. (14): the reset is a jump of phi_ref, as a mask.
  do_reset = any_strike & (p.reset > 0.5) & (t < p.reset_until)
  phi_reset = jnp.asarray(strike_phase(p.legs))[leg] + p.alpha
  phi_on = jnp.mod(s.phi_ref + s.omega_hat * dt, TWO_PI)
  error = jnp.mod(phi_on - phi_reset + jnp.pi, TWO_PI) - jnp.pi
  phi_ref = jnp.where(do_reset, jnp.mod(phi_reset + reset_curve(p, error), TWO_PI), phi_on)

  # Limb oscillators: Eq. (9) plus continuous coupling to phi_ref; Eq. (2) for the amplitudes.
  omega = jnp.where(any_strike, omega_hat, s.omega)
  diff = s.phi[None, :] - s.phi[:, None]  # [i, j] = phi_j - phi_i
  pull = p.C * jnp.sin(diff)
  bias = coupling_bias(p.legs)
  if bias.any():  # static: legs neither in nor out of phase
    pull = pull - bias * jnp.cos(diff)
  offset = limb_offset(p.legs)
  dphi = omega + p.kappa * jnp.sum(pull, axis=1) + p.kappa_ref * jnp.sin(s.phi_ref + offset - s.phi)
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
