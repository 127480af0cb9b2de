"""MJX rollouts: the controller and the physics stepped together in one `lax.scan`.

A rollout starts from an (mjx.Data, ControllerState) pair, optionally pushes the torso, and returns
a compact `Summary` (heel strikes, fall time and cause, distance, adapted frequency) and, on
request, a decimated trace. Everything here is a pure function of its arguments; the sweep vmaps
it over cases.
"""

import functools

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
from mujoco import mjx

from mjxwalk.base._pytree import pytree_dataclass
from mjxwalk.core import biped, physics
from mjxwalk.core.controller import ControllerParams, ControllerState, Sensors, controller_step

NO_STRIKE_LIMIT = 2.0  # s without a heel strike counts as a fall (docs/design.md)
DIVERGED_SPEED = 1e3  # |qvel| beyond this is blown-up physics
# The steady gait's band at a heel strike, per component of strike_state: positions (m, rad),
# velocities (m/s, rad/s), phi_ref (rad). The unperturbed gait repeats within about half of it
# from stride to stride (pitch rate, the noisiest, within 0.15 rad/s); a robot that is falling
# is outside it by 1-10x at every strike (docs/design.md, the protocol).
BAND_QPOS, BAND_QVEL, BAND_PHASE = 0.02, 0.25, 0.1
# A gait that a push shifted (a hard push with reset can leave the adapted frequency higher, and
# the gait walks on a neighbouring cycle) converges too: a strike within BAND_WIDE bands of the
# steady gait that repeats the same leg's previous strike within BAND_REPEAT of the band.
BAND_REPEAT, BAND_WIDE = 0.5, 2.0


@pytree_dataclass
class Push:
  """A horizontal force on the torso: force, N (+x forward); t_start, s; duration, s."""

  force: jax.Array
  t_start: jax.Array
  duration: jax.Array


def no_push() -> Push:
  """A push of zero force."""
  f = lambda x: jnp.asarray(x, float)
  return Push(force=f(0.0), t_start=f(0.0), duration=f(0.0))


@pytree_dataclass
class Summary:
  """steps: heel strikes before any fall; fell: bool; fall_time: s (inf if none); fall_cause:
  biped.FALL_* code; strike_t, strike_x: (S,) time, s, and hip x, m, of each strike (NaN
  past the last); strike_leg: (S,) leg of each strike (-1 past the last); x: final hip x, m;
  t: final time, s; omega_hat: final adapted frequency, rad/s; t0: start time, s; stop_after:
  heel strikes after which the summary is final (the case is done); ref: (L, D) the steady
  gait's strike_state after each leg's heel strike (left 0, right 1), or (L, 0) for none; last:
  (L, D) the strike_state at each leg's last counted strike (NaN before the first); band:
  consecutive heel strikes so far near the steady gait (`near_steady`); converge_after: this many
  such strikes also make the summary final, as converged back to a steady gait (0: never);
  band_scale: (D,) a factor on each component's band in that test (ones: the band; inf: a
  component the test ignores); repeat_bands: > 0, a strike that repeats its leg's previous one
  within this many bands passes the test too (a steady gait, not necessarily the one of ref: ref
  may be a gait still drifting when it was taken; 0: near_steady alone)."""

  steps: jax.Array
  fell: jax.Array
  fall_time: jax.Array
  fall_cause: jax.Array
  strike_t: jax.Array
  strike_x: jax.Array
  strike_leg: jax.Array
  x: jax.Array
  t: jax.Array
  omega_hat: jax.Array
  t0: jax.Array
  stop_after: jax.Array
  ref: jax.Array
  last: jax.Array
  band: jax.Array
  converge_after: jax.Array
  band_scale: jax.Array
  repeat_bands: jax.Array

  def converged(self):
    """Back on the steady gait: converge_after consecutive heel strikes within its band."""
    return (self.converge_after > 0) & (self.band >= self.converge_after)

  def done(self):
    """Whether nothing more can change: fallen, stop_after strikes counted, or converged."""
    return self.fell | (self.steps >= self.stop_after) | self.converged()


def read_sensors(ix: biped.Index, d) -> Sensors:
  """The robot's sensors from MJX (or MuJoCo C) data."""
  return Sensors(
    time=d.time,
    q=biped.joint_angles(ix, d.qpos),
    dq=biped.joint_rates(ix, d.qvel),
    contact=biped.foot_contact(ix, d.sensordata),
    pitch=d.qpos[ix.pitch],
    pitch_rate=d.qvel[ix.dpitch],
  )


def push_wrench(ix: biped.Index, push: Push, d):
  """xfrc_applied (nbody, 6) with the push on the torso while it lasts: the force along x at the
  model's "push" site, as a force at the torso's centre of mass and its moment about y (the arm
  from the step's kinematics; zero for the shipped model, whose push site is at the centre)."""
  on = (d.time >= push.t_start) & (d.time < push.t_start + push.duration)
  f = jnp.where(on, push.force, 0.0)
  arm_z = d.site_xpos[ix.push_site, 2] - d.xipos[ix.torso_body, 2]
  return jnp.zeros_like(d.xfrc_applied).at[ix.torso_body, 0].set(f).at[ix.torso_body, 4].set(arm_z * f)


def init_summary(
  max_strikes: int, t0, stop_after=2**30, ref=None, converge_after=0, band_scale=None, repeat_bands=0.0
) -> Summary:
  """An empty summary for a rollout starting at time t0 (ref, converge_after, band_scale,
  repeat_bands: see Summary; band_scale None: ones)."""
  f = float
  ref = jnp.zeros((2, 0), f) if ref is None else jnp.asarray(ref, f)  # no ref: its leg count is not used
  band_scale = jnp.ones(ref.shape[-1], f) if band_scale is None else jnp.asarray(band_scale, f)
  return Summary(
    steps=jnp.int32(0),
    fell=jnp.bool_(False),
    fall_time=jnp.asarray(jnp.inf, f),
    fall_cause=jnp.int32(0),
    strike_t=jnp.full(max_strikes, jnp.nan, f),
    strike_x=jnp.full(max_strikes, jnp.nan, f),
    strike_leg=jnp.full(max_strikes, -1, jnp.int32),
    x=jnp.asarray(0.0, f),
    t=jnp.asarray(t0, f),
    omega_hat=jnp.asarray(0.0, f),
    t0=jnp.asarray(t0, f),
    stop_after=jnp.asarray(stop_after, jnp.int32),
    ref=ref,
    last=jnp.full_like(ref, jnp.nan),
    band=jnp.int32(0),
    converge_after=jnp.asarray(converge_after, jnp.int32),
    band_scale=band_scale,
    repeat_bands=jnp.asarray(repeat_bands, f),
  )


def strike_state(ix: biped.Index, cs: ControllerState, d):
  """The state compared with the steady gait at a heel strike: qpos without the forward
  position, qvel, phi_ref (nq - 1 + nv + 1,)."""
  keep = np.array([i for i in range(d.qpos.shape[-1]) if i != ix.root_x])
  return jnp.concatenate([d.qpos[keep], d.qvel, cs.cpg.phi_ref[None]])


def rates_free(ix: biped.Index, nq: int, nv: int):
  """A band_scale (Summary) that leaves the joint rates out of the converged test: at the tick a
  heel strike is counted they are sampled inside the impact, and a steady gait's repeat from one
  stride to the next by up to several bands there (docs/performance.md, the scorer)."""
  scale = np.ones(nq - 1 + nv + 1, np.float32)
  scale[nq - 1 + np.asarray(ix.dq)] = np.inf
  return scale


def strike_band(d):
  """The band (BAND_*) per component of strike_state, for data d's model (static numpy)."""
  nq, nv = d.qpos.shape[-1], d.qvel.shape[-1]
  return np.concatenate([np.full(nq - 1, BAND_QPOS), np.full(nv, BAND_QVEL), [BAND_PHASE]]).astype(np.float32)


def in_band(x, ref, band):
  """Whether strike_state x lies within band of the steady gait's ref (phi_ref wrapped); False
  where ref is NaN."""
  diff = x - ref
  diff = diff.at[-1].set(jnp.mod(diff[-1] + jnp.pi, 2 * jnp.pi) - jnp.pi)
  return jnp.all(jnp.abs(diff) <= band)


def near_steady(x, ref, last, band):
  """Whether a heel strike's strike_state x is on a steady gait: within band of the steady
  gait's ref, or within BAND_WIDE bands of it while repeating last (the same leg's previous
  strike) within BAND_REPEAT bands."""
  return in_band(x, ref, band) | (in_band(x, ref, BAND_WIDE * band) & in_band(x, last, BAND_REPEAT * band))


def on_gait(sm: Summary, x, leg, band):
  """Whether leg's heel strike at strike_state x is back on a steady gait: near_steady with the
  band scaled by sm.band_scale, or (sm.repeat_bands > 0) repeating the leg's previous strike
  within that many bands."""
  b = band * sm.band_scale
  near = near_steady(x, sm.ref[leg], sm.last[leg], b)
  return near | ((sm.repeat_bands > 0) & in_band(x, sm.last[leg], sm.repeat_bands * b))


def counted_strike(cs_old: ControllerState, cs: ControllerState):
  """A heel strike that counts as a step: of the other leg than the last one."""
  strike = jnp.any(cs.cpg.strike)
  return strike & (cs.cpg.last_leg != cs_old.cpg.last_leg)


def bookkeep(ix, sm: Summary, cs_old: ControllerState, cs: ControllerState, d) -> Summary:
  """Counts steps (heel strikes of the other leg than the last one) and detects the first fall:
  hip or pitch past its limit, no heel strike for NO_STRIKE_LIMIT s, or blown-up physics."""
  c = cs.cpg
  leg = c.last_leg
  x = d.qpos[ix.root_x]
  t = d.time
  finite = jnp.all(jnp.isfinite(d.qpos)) & jnp.all(jnp.abs(d.qvel) < DIVERGED_SPEED)
  last = jnp.maximum(c.t_strike, sm.t0)
  cause = jnp.where(
    ~finite,
    biped.FALL_DIVERGED,
    jnp.where(t - last > NO_STRIKE_LIMIT, biped.FALL_NO_STRIKE, biped.fall_cause(ix, d.qpos)),
  )
  alive = ~sm.done()
  falls = alive & (cause != biped.FALL_NONE)
  counts = alive & counted_strike(cs_old, cs)
  k = sm.steps
  band, last = sm.band, sm.last
  if sm.ref.shape[-1]:  # a steady gait to converge to (static shape: no branch on values)
    state = strike_state(ix, cs, d)
    near = on_gait(sm, state, leg, strike_band(d))
    band = jnp.where(counts, jnp.where(near & ~falls, band + 1, 0), band)
    last = jnp.where(counts, sm.last.at[leg].set(state), sm.last)
  return Summary(
    steps=k + counts.astype(jnp.int32),
    fell=sm.fell | falls,
    fall_time=jnp.where(falls, t, sm.fall_time),
    fall_cause=jnp.where(falls, cause, sm.fall_cause),
    strike_t=jnp.where(counts, sm.strike_t.at[k].set(t, mode="drop"), sm.strike_t),
    strike_x=jnp.where(counts, sm.strike_x.at[k].set(x, mode="drop"), sm.strike_x),
    strike_leg=jnp.where(counts, sm.strike_leg.at[k].set(leg, mode="drop"), sm.strike_leg),
    x=jnp.where(alive, x, sm.x),
    t=jnp.where(alive, t, sm.t),
    omega_hat=jnp.where(alive, c.omega_hat, sm.omega_hat),
    t0=sm.t0,
    stop_after=sm.stop_after,
    ref=sm.ref,
    last=last,
    band=band,
    converge_after=sm.converge_after,
    band_scale=sm.band_scale,
    repeat_bands=sm.repeat_bands,
  )


def _trace_row(ix, d, cs: ControllerState, tau, force):
  c = cs.cpg
  return dict(
    t=d.time,
    q=biped.joint_angles(ix, d.qpos),
    q_des=cs.q_des,
    tau=tau,
    phi_ref=c.phi_ref,
    phi=c.phi,
    omega_hat=c.omega_hat,
    hip_z=biped.hip_height(ix, d.qpos),
    pitch=biped.torso_pitch(ix, d.qpos),
    x=d.qpos[ix.root_x],
    contact=c.contact,
    strike=c.strike,
    force=force,
    qpos=d.qpos,
    qvel=d.qvel,
  )


def physics_tick(
  m,
  ix,
  p: ControllerParams,
  cs: ControllerState,
  d,
  push: Push,
  linalg: str = "mjx",
  loops: physics.Loops = physics.UNROLLED,
):
  """One control tick and one physics step (linalg: physics.LINALG, loops: physics.Loops).
  Returns (ControllerState, Data, torque, force)."""
  cs, tau = controller_step(p, cs, read_sensors(ix, d))
  xfrc = push_wrench(ix, push, d)
  d = d.replace(ctrl=biped.ctrl_from_torque(ix, tau), xfrc_applied=xfrc)
  return cs, physics.step(m, d, linalg, loops), tau, xfrc[ix.torso_body, 0]


def tick(m, ix, p: ControllerParams, push: Push, carry, linalg: str = "mjx", loops: physics.Loops = physics.UNROLLED):
  """One step of a rollout: carry (ControllerState, Data, Summary) a control tick and a physics
  step on, the summary kept. Returns (carry, (torque, force)). The sweep's programs scan it with
  the batch inside (a vmap of tick in the loop's body), so that its trace is one pass; a vmap of
  a scan traces the body, then batches that trace (half as much Python again)."""
  cs, d, sm = carry
  cs_new, d, tau, force = physics_tick(m, ix, p, cs, d, push, linalg, loops)
  return (cs_new, d, bookkeep(ix, sm, cs, cs_new, d)), (tau, force)


@functools.partial(jax.jit, static_argnames=("ix", "n_steps", "max_strikes", "trace_every", "unroll", "linalg"))
def rollout(
  m: mjx.Model,
  ix: biped.Index,
  p: ControllerParams,
  cs: ControllerState,
  d: mjx.Data,
  push: Push,
  n_steps: int,
  max_strikes: int = 128,
  trace_every: int = 0,
  sm: Summary = None,
  unroll: int = 1,
  linalg: str = "mjx",
):
  """Runs n_steps physics steps from (cs, d). Returns (Summary, ControllerState, Data, trace).

  trace_every > 0 records a row every trace_every steps (n_steps must be a multiple), else trace
  is None. The first fall (or sm.stop_after strikes) makes the summary final; the physics runs
  on. Pass the summary of a previous call as `sm` to continue it (max_strikes is then its own).
  unroll: steps (or trace rows) per turn of the loop (lax.scan's unroll). linalg: physics.LINALG.
  """
  every = trace_every if trace_every > 0 else 1
  if n_steps % every:
    raise ValueError(f"n_steps={n_steps} must be a multiple of trace_every={trace_every}")

  def outer(carry, _):
    carry, (tau, force) = jax.lax.scan(lambda c, _: tick(m, ix, p, push, c, linalg), carry, None, length=every)
    cs, d, _ = carry
    row = _trace_row(ix, d, cs, tau[-1], force[-1]) if trace_every > 0 else None
    return carry, row

  carry0 = (cs, d, init_summary(max_strikes, d.time) if sm is None else sm)
  (cs, d, sm), trace = jax.lax.scan(outer, carry0, None, length=n_steps // every, unroll=unroll)
  return sm, cs, d, trace


def put(m: mujoco.MjModel, qpos, qvel):
  """(mjx.Model, mjx.Data) on the default device for a MuJoCo model and start state."""
  return put_model(m), put_data(m, qpos, qvel)


def put_model(m: mujoco.MjModel) -> mjx.Model:
  # MJX's default is jax.devices()[0]: another process's under jax.distributed
  return mjx.put_model(m, device=jax.local_devices()[0], impl="jax")


def put_data(m: mujoco.MjModel, qpos, qvel) -> mjx.Data:
  """The start state (qpos, qvel), forward-computed by MuJoCo C, as mjx.Data on the default device."""
  dc = mujoco.MjData(m)
  dc.qpos[:] = qpos
  dc.qvel[:] = qvel
  mujoco.mj_forward(m, dc)
  d = mjx.put_data(m, dc, device=jax.local_devices()[0], impl="jax")
  # Under jax_enable_x64 MJX's step returns its contacts' indices as int64: the start state's too
  return jax.tree.map(lambda a: a.astype(int) if jnp.issubdtype(a.dtype, jnp.integer) else a, d)
