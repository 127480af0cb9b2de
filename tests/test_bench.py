"""The benchmark: its numpy baseline computes what the JAX controller computes; its run publishes as it measures."""

import json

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


def test_run_emits_after_each_measurement(monkeypatch):
  """The baseline comes first and each measurement is published as it lands, so a run stopped by a
  time limit keeps its numbers; the ratio is best kernel rate / baseline rate."""
  import os
  monkeypatch.delenv("JAX_PLATFORMS", raising=False)
  seen = []
  doc = bench.run([4], window_steps=20, windows=1, baseline_seconds=0.5, procs=1,
                  emit=lambda d: seen.append(json.loads(json.dumps(d, default=float))))
  assert "JAX_PLATFORMS" not in os.environ  # the workers' CPU-only setting is not left behind
  assert seen[0]["baseline"]["procs"] == 1 and seen[0]["rows"] == [] and seen[0]["ratio"] is None
  assert seen[0]["baseline"]["walked_m"] > 0  # the baseline robot walked forward
  assert len(seen) >= 2 and seen[-1]["rows"][0]["batch"] == 4
  assert doc["ratio"] == doc["best_env_steps_per_s"] / doc["baseline_steps_per_s"]
  assert doc["best_batch"] == 4 and doc["best_env_steps_per_s"] > 0
  assert doc["linalg"] == "mjx"  # the default, "auto", on the CPU (as a sweep's)
