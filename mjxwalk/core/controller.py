"""The controller: CPG -> trajectory generator -> PD with torque limits (paper Fig. 1).

`controller_step(params, state, sensors) -> (state, torque)` is the one implementation used by the
MJX rollouts, the sweeps and the hardware loop. The trajectory generator is static: "dmp" (the
learned rhythmic DMPs, the paper's controller) or "pattern" (the analytic phase pattern of
docs/design.md that walks the robot to make the demonstration the DMPs learn from).
"""

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.base._pytree import pytree_dataclass, static_field
from mjxwalk.base.constants import TWO_PI
from mjxwalk.core import cpg, dmp


@pytree_dataclass
class Sensors:
  """What the robot reports each tick: time, s; q, dq: (J,) joint angles, rad, and rates, rad/s
  (the joints leg by leg: biped.JOINTS for the shipped biped); contact: (L,) bool foot switches,
  one per leg (left, right); pitch, pitch_rate: the
  torso's pitch, rad (> 0 leans forward), and its rate, rad/s (an IMU's; read only by a controller
  with posture feedback, ControllerParams.posture)."""

  time: jax.Array
  q: jax.Array
  dq: jax.Array
  contact: jax.Array
  pitch: jax.Array = 0.0
  pitch_rate: jax.Array = 0.0


@pytree_dataclass
class PatternParams:
  """Hip h0 + A cos(phi - c); knee k0 + Ak sin^2(s / w) for s = mod(phi - ck - pi, 2pi) < pi w."""

  A: jax.Array
  h0: jax.Array
  c: jax.Array
  Ak: jax.Array
  k0: jax.Array
  ck: jax.Array
  w: jax.Array


def default_pattern() -> PatternParams:
  """The hip/knee pattern of docs/design.md, which walks with alpha = 0: its left heel strike is
  the phase frame's 0."""
  f = lambda x: jnp.asarray(x, float)
  return PatternParams(A=f(0.31), h0=f(0.16), c=f(-1.3), Ak=f(0.36), k0=f(0.12), ck=f(0.42), w=f(0.45))


def joint_role(legs=cpg.BIPED) -> np.ndarray:
  """(J,) each joint's place in its leg: 0 its hip, 1 its knee, 2 its ankle, ..."""
  return np.concatenate([np.arange(n) for n in legs])


def pattern(p: PatternParams, phi, legs=cpg.BIPED):
  """(angles, d angles / d phi) for limb phases phi (J,) of a layout (legs: joints per leg): the
  hip pattern at each leg's first joint, the knee's at its second; a third (an ankle, dorsiflexion
  > 0) keeps the foot parallel to the torso, knee - hip; any further joint holds 0."""
  role = joint_role(legs)
  hip = p.h0 + p.A * jnp.cos(phi - p.c)
  dhip = -p.A * jnp.sin(phi - p.c)
  s = jnp.mod(phi - p.ck - jnp.pi, TWO_PI)
  swing = s < jnp.pi * p.w
  knee = p.k0 + jnp.where(swing, p.Ak * jnp.sin(s / p.w) ** 2, 0.0)
  dknee = jnp.where(swing, p.Ak * jnp.sin(2.0 * s / p.w) / p.w, 0.0)
  is_hip = jnp.array(role == 0)
  q, dq = jnp.where(is_hip, hip, knee), jnp.where(is_hip, dhip, dknee)
  if role.max() > 1:  # static: legs with ankles
    # each joint's leg's hip and knee (the same phase for the joints of a leg)
    q = jnp.where(jnp.array(role == 2), knee - hip, jnp.where(jnp.array(role > 2), 0.0, q))
    dq = jnp.where(jnp.array(role == 2), dknee - dhip, jnp.where(jnp.array(role > 2), 0.0, dq))
  return q, dq


@pytree_dataclass
class ControllerParams:
  """cpg, dmp, pattern: the generators' parameters (the layout: cpg.legs); kp: (J,) N m/rad; kd:
  (J,) N m s/rad; tau_max: (J,) joint torque limits, N m; dt: control period, s; generator: "dmp" or "pattern";
  posture (static): whether the stance hips also hold the torso upright, with posture_gain (2,)
  = (N m/rad, N m s/rad) on its pitch and pitch rate (a robot card's [posture]: a torso whose
  centre of mass is above the hips; the shipped biped's hangs below them and has none)."""

  cpg: cpg.CPGParams
  dmp: dmp.DMPParams
  pattern: PatternParams
  kp: jax.Array
  kd: jax.Array
  tau_max: jax.Array
  dt: jax.Array
  posture_gain: jax.Array = None
  generator: str = static_field("dmp")
  posture: bool = static_field(False)


@pytree_dataclass
class ControllerState:
  """cpg and dmp states, and the last desired angles q_des and rates dq_des, (J,)."""

  cpg: cpg.CPGState
  dmp: dmp.DMPState
  q_des: jax.Array
  dq_des: jax.Array


# The PD gains a sweep may set, every leg alike: name -> (ControllerParams field, joint_role)
GAIN_AXES = {"hip_kp": ("kp", 0), "knee_kp": ("kp", 1), "hip_kd": ("kd", 0), "knee_kd": ("kd", 1)}


def gain_joints(name: str, legs=cpg.BIPED) -> tuple:
  """The joints (indices) a GAIN_AXES name sets: every leg's hip, or every leg's knee."""
  return tuple(int(i) for i in np.flatnonzero(joint_role(legs) == GAIN_AXES[name][1]))


def default_gains(base=None, legs=cpg.BIPED, **gains):
  """(kp, kd, tau_max) of docs/design.md (or base: a robot card's (kp, kd, tau_max), each (J,)),
  joint order, joint side (the knee motor's gear included); gains: GAIN_AXES names and values
  (N m/rad, N m s/rad) in place of those, on every leg's joints of that role (legs: the layout)."""
  if base is None:
    if tuple(legs) != cpg.BIPED:
      raise ValueError(f"a robot of legs {tuple(legs)} needs its own gains (a robot card's [pd])")
    base = ([17.0, 19.0, 17.0, 19.0], [0.29, 0.81, 0.29, 0.81], [4.0, 4.0, 4.0, 4.0])
  g = dict(kp=jnp.array(base[0], float), kd=jnp.array(base[1], float))
  for name, v in gains.items():
    field = GAIN_AXES[name][0]
    g[field] = g[field].at[jnp.array(gain_joints(name, legs))].set(v)
  return g["kp"], g["kd"], jnp.array(base[2], float)


def axis_value(p: "ControllerParams", name: str) -> float:
  """The value of a sweep axis (spec.PARAMS: a CPG parameter, a knot prc_c<k> or a gain) in p, as
  the shortest decimal its float32 rounds to (0.05, not 0.0500000007)."""
  if name in GAIN_AXES:
    x = getattr(p, GAIN_AXES[name][0])[gain_joints(name, p.cpg.legs)[0]]
  else:
    x = p.cpg.prc_curve[int(name[5:])] if name.startswith("prc_c") else getattr(p.cpg, name)
  v = np.asarray(x)
  return float(str(v)) if v.dtype == np.float32 else float(v)


def pd_torque(p: ControllerParams, q_des, dq_des, q, dq):
  """Joint torques tracking desired angle and rate, clamped to +-tau_max."""
  tau = p.kp * (q_des - q) + p.kd * (dq_des - dq)
  return jnp.clip(tau, -p.tau_max, p.tau_max)


def posture_torque(p: ControllerParams, sensors: Sensors, tau):
  """tau with the torso's posture held by the stance hips: -(kp pitch + kd pitch_rate) shared
  among the legs whose foot switch is pressed (a hip torque > 0 flexes the hip and pitches the
  torso forward), clamped to +-tau_max."""
  stance = sensors.contact.astype(tau.dtype)
  share = stance / jnp.maximum(stance.sum(), 1.0)
  corr = -(p.posture_gain[0] * sensors.pitch + p.posture_gain[1] * sensors.pitch_rate)
  hips = np.flatnonzero(joint_role(p.cpg.legs) == 0)  # each leg's first joint, its hip
  tau = tau.at[jnp.array(hips)].add(corr * share)
  return jnp.clip(tau, -p.tau_max, p.tau_max)


def init_state(p: ControllerParams, phi_ref, contact=None) -> ControllerState:
  """Controller state at reference phase phi_ref, the DMPs on their limit cycles."""
  c = cpg.init_state(p.cpg, phi_ref, contact)
  if p.generator == "dmp":
    d = dmp.init_state(p.dmp, c.phi, c.r, p.cpg.omega0, p.dt)
    q_des = d.y
    dq_des = dmp.velocity(p.dmp, d, c.phi, c.r, c.omega)
  else:
    n = sum(p.cpg.legs)
    d = dmp.DMPState(y=jnp.zeros(n), z=jnp.zeros(n))
    q_des, dphase = pattern(p.pattern, c.phi, p.cpg.legs)
    dq_des = dphase * c.omega
  return ControllerState(cpg=c, dmp=d, q_des=q_des, dq_des=dq_des)


def controller_step(p: ControllerParams, s: ControllerState, sensors: Sensors):
  """One control tick: CPG update from the foot switches, desired trajectory, PD torque.

  Returns (state, torque) with torque (J,) joint-side N m, the joints leg by leg.
  """
  c = cpg.cpg_step(p.cpg, s.cpg, sensors.contact, sensors.time, p.dt)
  if p.generator == "dmp":
    d, dq_des = dmp.dmp_step(p.dmp, s.dmp, s.cpg.phi, s.cpg.r, s.cpg.omega, p.dt)
    q_des = s.dmp.y
  elif p.generator == "pattern":
    d = s.dmp
    q_des, dphase = pattern(p.pattern, s.cpg.phi, p.cpg.legs)
    dq_des = dphase * s.cpg.omega
  else:
    raise ValueError(f"generator must be 'dmp' or 'pattern', got {p.generator!r}")
  tau = pd_torque(p, q_des, dq_des, sensors.q, sensors.dq)
  if p.posture:
    tau = posture_torque(p, sensors, tau)
  return ControllerState(cpg=c, dmp=d, q_des=q_des, dq_des=dq_des), tau


def make_params(
  dmp_params=None,
  generator: str = "dmp",
  dt: float = 0.001,
  gains=None,
  posture=None,
  legs=cpg.BIPED,
  **changes,
) -> ControllerParams:
  """Controller parameters with the default gains and CPG, changes (GAIN_AXES names, cpg.CPGParams
  fields, prc_c<k>) applied (`walk.default_params` loads the shipped DMP weights; this core module
  reads no files). gains: a robot's (kp, kd, tau_max) in place of the defaults; posture: its
  (kp, kd) on the torso's pitch (None: no posture feedback); legs: joints per leg (the layout)."""
  n = sum(legs)
  if dmp_params is None:
    if generator == "dmp":
      raise ValueError("generator 'dmp' needs dmp_params (e.g. mjxwalk.robot.demo.load_weights())")
    else:
      c, h = dmp.kernel_grid(25)
      dmp_params = dmp.DMPParams(
        w=jnp.zeros((n, 25, 2)),
        c=c,
        h=h,
        y_m=jnp.zeros(n),
        alpha_z=jnp.asarray(25.0, float),
        beta_z=jnp.asarray(6.25, float),
      )
  kp, kd, tau_max = default_gains(gains, legs, **{k: v for k, v in changes.items() if k in GAIN_AXES})
  if dmp_params.w.shape[0] != n or kp.shape != (n,):
    got = f"the DMPs have {dmp_params.w.shape[0]}, the gains {kp.shape[0]}"
    raise ValueError(f"legs {tuple(legs)} have {n} joints; {got}")
  return ControllerParams(
    cpg=cpg.default_params(legs, **{k: v for k, v in changes.items() if k not in GAIN_AXES}),
    dmp=dmp_params,
    pattern=default_pattern(),
    kp=kp,
    kd=kd,
    tau_max=tau_max,
    dt=jnp.asarray(dt, float),
    posture_gain=None if posture is None else jnp.asarray(posture, float),
    generator=generator,
    posture=posture is not None,
  )
