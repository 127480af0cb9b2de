"""The benchmark's baseline: what a user without MJX would write. MuJoCo C steps the same model
with the same controller maths in numpy (`NumpyController`), one process per CPU core.
tests/test_bench.py pins NumpyController to the JAX controller_step, so the two cannot drift apart.
"""

import multiprocessing as mp
import os
import time

import numpy as np

from mjxwalk.core import biped
from mjxwalk.core import cpg as cpg_mod
from mjxwalk.robot import gait


class NumpyController:
  """The controller maths of mjxwalk.core.controller (CPG, DMP, PD) in plain numpy, for the baseline.

  What a user without MJX would write for MuJoCo C. tests/test_bench.py pins it to the JAX
  controller_step, so the two cannot drift apart.
  """

  def __init__(self, p, cs):
    g = lambda a: np.asarray(a, np.float64)
    c, d = p.cpg, p.dmp
    self.K0, self.anneal, self.alpha, self.reset = float(c.K0), float(c.anneal), float(c.alpha), float(c.reset)
    self.kappa, self.kref, self.mu, self.r0, self.min_air = (
      float(c.kappa),
      float(c.kappa_ref),
      float(c.mu),
      g(c.r0),
      float(c.min_air),
    )
    self.C, self.w, self.c, self.h, self.ym = g(c.C), g(d.w), g(d.c), g(d.h), g(d.y_m)
    self.az, self.bz = float(d.alpha_z), float(d.beta_z)
    self.kp, self.kd, self.tmax, self.dt = g(p.kp), g(p.kd), g(p.tau_max), float(p.dt)
    s = cs.cpg
    self.phi_ref, self.om_hat, self.phi, self.om, self.r = (
      float(s.phi_ref),
      float(s.omega_hat),
      g(s.phi),
      g(s.omega),
      g(s.r),
    )
    self.n, self.t_strike, self.contact, self.t_off = 0, -np.inf, np.asarray(s.contact, bool), g(s.t_off)
    self.y, self.z = g(cs.dmp.y), g(cs.dmp.z)
    self.off = np.asarray(cpg_mod.LIMB_OFFSET, np.float64)
    self.strike_phase = np.asarray(cpg_mod.STRIKE_PHASE, np.float64)

  def step(self, t, q, dq, contact):
    """One tick: returns joint torques (4,)."""
    two_pi = 2 * np.pi
    psi = np.exp(-self.h * (np.mod(self.phi, two_pi)[:, None] - self.c) ** 2)
    v = np.stack([self.r * np.cos(self.phi), self.r * np.sin(self.phi)], 1)
    f = np.sum(psi * np.einsum("jnk,jk->jn", self.w, v), 1) / np.sum(psi, 1)
    dy = self.om * (self.z + f)
    q_des = self.y
    tau = np.clip(self.kp * (q_des - q) + self.kd * (dy - dq), -self.tmax, self.tmax)
    self.z = self.z + self.dt * self.om * self.az * (self.bz * (self.ym - self.y) - self.z)
    self.y = self.y + self.dt * dy
    strike = contact & ~self.contact & (t - self.t_off >= self.min_air)
    phi_ref_old = self.phi_ref
    om_hat_old = self.om_hat
    if strike.any():
      leg = 0 if strike[0] else 1
      self.n += 1
      if self.n > 1:
        gain = self.K0 / max(self.n - 1, 1) ** self.anneal
        self.om_hat = om_hat_old + gain * (np.pi / (t - self.t_strike) - om_hat_old)
      self.t_strike = t
      self.om = np.full(4, self.om_hat)
    om_limb = self.om
    if strike.any() and self.reset > 0.5:
      self.phi_ref = np.mod(self.strike_phase[leg] + self.alpha, two_pi)
    else:
      self.phi_ref = np.mod(phi_ref_old + om_hat_old * self.dt, two_pi)
    diff = self.phi[None, :] - self.phi[:, None]
    dphi = (
      om_limb + self.kappa * np.sum(self.C * np.sin(diff), 1) + self.kref * np.sin(phi_ref_old + self.off - self.phi)
    )
    self.r = self.r + self.dt * om_limb * self.mu * (self.r0 - self.r)
    self.phi = np.mod(self.phi + self.dt * dphi, two_pi)
    self.t_off = np.where(~contact & self.contact, t, self.t_off)
    self.contact = contact
    return tau


def _baseline_worker(args):
  seconds, opts = args
  import mujoco

  m = biped.load_model(**opts)
  ix = biped.Index.of(m)
  p = gait.default_params()
  cs, qpos, qvel = gait.start(m, p)
  d = mujoco.MjData(m)
  d.qpos[:], d.qvel[:] = qpos, qvel
  ctl = NumpyController(p, cs)
  q_i, dq_i, touch = list(ix.q), list(ix.dq), list(ix.touch)
  steps, t0 = 0, time.perf_counter()
  while time.perf_counter() - t0 < seconds:
    for _ in range(1000):
      tau = ctl.step(d.time, d.qpos[q_i], d.qvel[dq_i], d.sensordata[touch] > 0)
      biped.set_ctrl(ix, d, tau)
      mujoco.mj_step(m, d)
    steps += 1000
  return steps, time.perf_counter() - t0, float(d.qpos[ix.root_x])


def measure_baseline(procs: int = None, seconds: float = 10.0, opts: dict = None):
  """Total MuJoCo C + numpy steps/s over `procs` processes (default: one per CPU core)."""
  procs = procs or len(os.sched_getaffinity(0))
  ctx = mp.get_context("spawn")
  # The workers' JAX (the controller's parameters are jnp arrays) stays on the CPU: on a GPU host
  # each worker would otherwise try to take the GPU that this process holds (out of memory).
  saved = os.environ.get("JAX_PLATFORMS")
  os.environ["JAX_PLATFORMS"] = "cpu"
  try:
    with ctx.Pool(procs) as pool:
      out = pool.map(_baseline_worker, [(seconds, opts or {})] * procs)
  finally:
    if saved is None:
      del os.environ["JAX_PLATFORMS"]
    else:
      os.environ["JAX_PLATFORMS"] = saved
  return dict(
    procs=procs,
    steps_per_s=float(sum(s / w for s, w, _ in out)),
    per_proc_steps_per_s=float(np.median([s / w for s, w, _ in out])),
    walked_m=float(np.median([x for _, _, x in out])),
  )
