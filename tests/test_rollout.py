"""MJX against MuJoCo C, vmapped rollouts against a loop, and the acceptance walk."""

import jax
import jax.numpy as jnp
import mujoco
import numpy as np

from mjxwalk.core import rollout
from mjxwalk.robot import walk

# Named tolerances for MJX (float32) against MuJoCo C (float64) on the same model and torques.
ONE_STEP_TOL = 1e-6  # max |qpos| difference after one step from the same state, m or rad
ONE_STEP_VEL_TOL = 1e-3  # ... and of |qvel| (contact impulses at heel strike), m/s or rad/s
OPEN_LOOP_TOL = 2e-3  # max |qpos| difference over 0.5 s of replayed torques (a heel strike included)


def c_data(model, qpos, qvel):
  d = mujoco.MjData(model)
  d.qpos[:], d.qvel[:] = qpos, qvel
  return d


def test_mjx_matches_mujoco_c_step_by_step(model, ix, short_trace):
  """From each MJX state of a walk, one MuJoCo C step with the same torque lands on MJX's next state."""
  _, tr = short_trace
  gear = np.array(ix.gear)
  d = mujoco.MjData(model)
  worst_q = worst_v = 0.0
  for k in range(1, 600):
    d.qpos[:], d.qvel[:] = tr["qpos"][k - 1], tr["qvel"][k - 1]
    d.ctrl[:] = tr["tau"][k] / gear
    mujoco.mj_step(model, d)
    worst_q = max(worst_q, np.max(np.abs(d.qpos - tr["qpos"][k])))
    worst_v = max(worst_v, np.max(np.abs(d.qvel - tr["qvel"][k])))
  assert worst_q < ONE_STEP_TOL, worst_q
  assert worst_v < ONE_STEP_VEL_TOL, worst_v


def _start_state(model, ix):
  from mjxwalk.robot import walk

  _, qpos, qvel = walk.start(model, walk.default_params())
  return qpos, qvel


def test_mjx_matches_mujoco_c_open_loop(model, ix, short_trace):
  """0.5 s of walking (first heel strike included): MuJoCo C fed MJX's torques tracks MJX."""
  sm, tr = short_trace
  assert np.isfinite(sm.strike_t[0]) and sm.strike_t[0] < 0.5  # the window holds a heel strike
  d = c_data(model, *_start_state(model, ix))
  gear = np.array(ix.gear)
  qs = []
  for k in range(500):
    d.ctrl[:] = tr["tau"][k] / gear
    mujoco.mj_step(model, d)
    qs.append(d.qpos.copy())
  err = np.max(np.abs(np.array(qs) - tr["qpos"][:500]))
  assert err < OPEN_LOOP_TOL, err


def test_vmap_equals_loop(model, ix, params, start):
  """A vmapped batch of pushed rollouts equals the same rollouts run one by one."""
  cs, _, _, mx, dx = start
  forces = jnp.array([0.0, 6.0, -4.0], jnp.float32)
  pushes = rollout.Push(force=forces, t_start=jnp.full(3, 0.3), duration=jnp.full(3, 0.1))
  run = lambda push: rollout.rollout(mx, ix, params, cs, dx, push, n_steps=1500)[0]
  batched = jax.device_get(jax.vmap(run)(pushes))
  for i in range(3):
    one = jax.device_get(run(jax.tree.map(lambda a: a[i], pushes)))
    for name in ("steps", "fell", "fall_cause"):
      assert getattr(batched, name)[i] == getattr(one, name)
    np.testing.assert_allclose(batched.strike_t[i], one.strike_t, atol=2e-3)
    np.testing.assert_allclose(batched.x[i], one.x, atol=1e-4)
  assert len({float(x) for x in batched.x}) == 3  # the pushes did change the walks


def test_large_push_topples(model, ix, params, start):
  cs, _, _, mx, dx = start
  # built as test_vmap_equals_loop's single runs are (the same dtypes), so the two share one compile
  pushes = rollout.Push(force=jnp.array([60.0], jnp.float32), t_start=jnp.full(1, 0.3), duration=jnp.full(1, 0.1))
  push = jax.tree.map(lambda a: a[0], pushes)
  sm = jax.device_get(rollout.rollout(mx, ix, params, cs, dx, push, n_steps=1500)[0])
  assert bool(sm.fell) and 0.3 < float(sm.fall_time) < 1.5


def test_the_default_robot_walks_with_and_without_reset():
  """The default robot (biped_fitted.xml, its carried K0 / kappa_ref / knee_kp) walks 16 s from the
  default start with and without reset: no fall, legs alternating, a step at least every 0.65 s
  (the free oscillator's 0.55 s without reset, 0.45-0.52 s with it: more slowly than the nominal
  robot's, under 0.45 s)."""
  for reset in (1.0, 0.0):
    r = walk.walk(16.0, reset=reset)
    assert not r.fell and r.steps >= 16.0 / 0.65, (reset, r.fall_time, r.fall_cause, r.steps)
    np.testing.assert_array_equal(r.strike_leg[1:], 1 - r.strike_leg[:-1])
    if reset:
      assert 0.45 <= r.period_s <= 0.52, r.period_s


def test_learned_dmps_walk_with_reset(walk_with_reset):
  """The issue's bar: >= 30 steps without a fall, period 0.30-0.45 s, speed 0.35-0.70 m/s."""
  r = walk_with_reset
  assert not r.fell, (r.fall_time, r.fall_cause)
  assert r.steps >= 30
  assert 0.30 <= r.period_s <= 0.45
  assert 0.35 <= r.speed_mps <= 0.70
  np.testing.assert_array_equal(r.strike_leg[1:], 1 - r.strike_leg[:-1])  # legs alternate


def test_near_steady_gait_in_its_band_or_repeating_near_it():
  """A strike is near the steady gait within its band, or within BAND_WIDE bands while
  repeating the same leg's previous strike within BAND_REPEAT bands; phi_ref's difference wraps."""
  band = np.array([0.02, 0.25, 0.1], np.float32)
  ref = np.array([0.0, 0.0, 3.1], np.float32)
  near = lambda x, last: bool(rollout.near_steady(jnp.array(x, jnp.float32), ref, jnp.array(last, jnp.float32), band))
  nan = [np.nan] * 3
  assert near([0.019, -0.24, -3.1], nan)  # in the band (phi_ref 0.08 rad away across 2 pi)
  assert not near([0.021, 0.0, 3.1], nan)  # just outside, nothing to repeat
  assert near([0.035, 0.4, 3.1], [0.03, 0.3, 3.12])  # 1.75 / 1.6 bands out, repeating within 0.25 / 0.4
  assert not near([0.035, 0.4, 3.1], [0.02, 0.4, 3.1])  # ... moved 0.75 of the band since the last strike
  assert not near([0.045, 0.0, 3.1], [0.045, 0.0, 3.1])  # repeating exactly, but 2.25 bands out
