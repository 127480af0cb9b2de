"""The benchmark: its numpy baseline computes what the JAX controller computes; its run publishes as it measures."""

import json

import jax
import mujoco
import numpy as np
import pytest

from mjxwalk.core import rollout
from mjxwalk.core.controller import controller_step
from mjxwalk.engine import programs
from mjxwalk.perf import baseline, bench
from mjxwalk.robot import walk


def _side_by_side(model, ix, params, ticks=3000):
  """The JAX controller_step and the numpy one on one MuJoCo C walk (the JAX torques drive it):
  (largest torque difference, N m, heel strikes, JAX's last state, the numpy controller)."""
  cs, qpos, qvel = walk.start(model, params)
  ref = baseline.NumpyController(params, cs)
  step = jax.jit(controller_step)
  d = mujoco.MjData(model)
  d.qpos[:], d.qvel[:] = qpos, qvel
  worst, strikes = 0.0, 0
  for _ in range(ticks):
    sens = rollout.read_sensors(ix, d)
    cs, tau = step(params, cs, sens)
    tau_np = ref.step(float(d.time), d.qpos[list(ix.q)], d.qvel[list(ix.dq)], d.sensordata[list(ix.touch)] > 0)
    worst = max(worst, float(np.max(np.abs(np.asarray(tau) - tau_np))))
    strikes += int(np.asarray(cs.cpg.strike).any())
    d.ctrl[:] = np.asarray(tau) / np.array(ix.gear)
    mujoco.mj_step(model, d)
  return worst, strikes, cs, ref


def test_numpy_baseline_matches_controller_step(model, ix, params):
  """Side by side on one MuJoCo C walk (3 s, heel strikes and resets included): same torques."""
  worst, strikes, cs, ref = _side_by_side(model, ix, params)
  assert strikes >= 6  # the comparison went through resets and frequency updates
  assert worst < 2e-3, worst  # N m; float32 (JAX) against float64 (numpy)
  assert abs(ref.om_hat - float(cs.cpg.omega_hat)) < 1e-4


def test_controller_in_float64_matches_numpy_to_rounding(model, ix):
  """Under jax.enable_x64 (what protocol.dtype = "float64" sets) the controller's parameters and
  state are float64 throughout, so its torques are the float64 numpy controller's to 1e-9 N m
  (float32 gives 1e-4-1e-3) over the same 3 s walk."""
  with jax.enable_x64(True):
    params = walk.default_params()
    worst, strikes, cs, ref = _side_by_side(model, ix, params)
    floats = [a.dtype for a in jax.tree.leaves((params, cs)) if jax.numpy.issubdtype(a.dtype, jax.numpy.floating)]
  assert floats and set(floats) == {np.dtype(np.float64)}, set(floats)
  assert strikes >= 6
  assert worst < 1e-9, worst
  assert abs(ref.om_hat - float(cs.cpg.omega_hat)) < 1e-12


@pytest.mark.slow
def test_run_emits_after_each_measurement(monkeypatch):
  """The baseline comes first and each measurement is published as it lands, so a run stopped by a
  time limit keeps its numbers; the ratio is best kernel rate / baseline rate. The solver's loops
  asked for reach the kernel and the document."""
  import os
  import types

  from mjxwalk.core import physics

  monkeypatch.delenv("JAX_PLATFORMS", raising=False)
  lowered, advance = [], programs.advance
  monkeypatch.setattr(
    programs, "advance", types.SimpleNamespace(lower=lambda *a: lowered.append(a[-1]) or advance.lower(*a))
  )
  seen, loops = [], physics.Loops("scan", "scan")
  doc = bench.run(
    [4],
    window_steps=20,
    windows=1,
    baseline_seconds=0.5,
    procs=1,
    emit=lambda d: seen.append(json.loads(json.dumps(d, default=float))),
    loops=loops,
  )
  assert lowered == [loops] and doc["loops"] == dict(iterations="scan", line_search="scan")
  assert "JAX_PLATFORMS" not in os.environ  # the workers' CPU-only setting is not left behind
  assert seen[0]["baseline"]["procs"] == 1 and seen[0]["rows"] == [] and seen[0]["ratio"] is None
  assert seen[0]["baseline"]["walked_m"] > 0  # the baseline robot walked forward
  assert len(seen) >= 2 and seen[-1]["rows"][0]["batch"] == 4
  assert doc["ratio"] == doc["best_env_steps_per_s"] / doc["baseline_steps_per_s"]
  assert doc["best_batch"] == 4 and doc["best_env_steps_per_s"] > 0
  assert doc["linalg"] == "mjx"  # the default, "auto", on the CPU (as a sweep's)
