"""The benchmark's numpy baseline computes what the JAX controller computes."""

import jax
import mujoco
import numpy as np

from mjxwalk import bench, rollout, walk
from mjxwalk.controller import controller_step


def test_numpy_baseline_matches_controller_step(model, ix, params):
  """Side by side on one MuJoCo C walk (3 s, heel strikes and resets included): same torques."""
  cs, qpos, qvel = walk.start(model, params)
  ref = bench.NumpyController(params, cs)
  step = jax.jit(controller_step)
  d = mujoco.MjData(model)
  d.qpos[:], d.qvel[:] = qpos, qvel
  worst, strikes = 0.0, 0
  for _ in range(3000):
    sens = rollout.read_sensors(ix, d)
    cs, tau = step(params, cs, sens)
    tau_np = ref.step(float(d.time), d.qpos[list(ix.q)], d.qvel[list(ix.dq)], d.sensordata[list(ix.touch)] > 0)
    worst = max(worst, float(np.max(np.abs(np.asarray(tau) - tau_np))))
    strikes += int(np.asarray(cs.cpg.strike).any())
    d.ctrl[:] = np.asarray(tau) / np.array(ix.gear)
    mujoco.mj_step(model, d)
  assert strikes >= 6  # the comparison went through resets and frequency updates
  assert worst < 2e-3, worst  # N m; float32 (JAX) against float64 (numpy)
  assert abs(ref.om_hat - float(cs.cpg.omega_hat)) < 1e-4
