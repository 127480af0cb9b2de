"""Robots of other shapes: the core takes n legs and any number of joints per leg (cpg.CPGParams.legs,
static), and a card of another shape (robots/biped7: three joints per leg) reaches the same
controller in MuJoCo C, MJX and the 1 kHz loop."""

import pathlib

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from mjxwalk.base.constants import TWO_PI
from mjxwalk.core import biped, controller, cpg
from mjxwalk.robot import card, gait

ROOT = pathlib.Path(__file__).resolve().parent.parent
BIPED7 = ROOT / "robots" / "biped7" / "card.toml"
wrap = lambda x: np.mod(np.asarray(x) + np.pi, TWO_PI) - np.pi


def test_the_biped_layout_is_eq_10():
  """For two legs the generalised coupling is the paper's C of Eq. (10), with no phase bias, and the
  legs strike at 0 and pi."""
  eq10 = [[0, 1, -1, -1], [1, 0, -1, -1], [-1, -1, 0, 1], [-1, -1, 1, 0]]
  np.testing.assert_array_equal(cpg.coupling((2, 2)), eq10)
  assert not cpg.coupling_bias((2, 2)).any()
  np.testing.assert_array_equal(cpg.strike_phase((2, 2)), np.array([0.0, np.pi], np.float32))
  np.testing.assert_array_equal(cpg.limb_offset((1, 3)), np.array([0.0, np.pi, np.pi, np.pi], np.float32))


@pytest.mark.parametrize("legs", [(2, 2, 2), (1, 1, 1, 1), (3, 3)])
def test_limb_oscillators_lock_to_their_legs_phases(legs):
  """Known solution of Eq. (9) with its phase bias: phi_i = phi_ref + theta_leg(i) is a fixed point
  of the phase differences (every coupling term 0), and a start 0.5 rad off it returns to it at the
  rate of the reference coupling (kappa_ref = 20 /s: by e^-20 in 1 s)."""
  p = cpg.default_params(legs, reset=0.0, min_air=10.0)
  s = cpg.init_state(p, 0.3)
  no_contact = jnp.zeros(len(legs), bool)
  s1 = cpg.cpg_step(p, s, no_contact, 0.0, 0.001)
  dphi = wrap(np.asarray(s1.phi) - np.asarray(s.phi)) / 0.001
  np.testing.assert_allclose(dphi, float(p.omega0), atol=2e-2)  # on the locked state: omega alone
  kick = 0.5 * np.cos(np.arange(sum(legs)))
  s = s.replace(phi=jnp.mod(s.phi + kick, TWO_PI))

  def body(s, k):
    return cpg.cpg_step(p, s, no_contact, k * 0.001, 0.001), None

  s, _ = jax.lax.scan(body, s, jnp.arange(1000))
  err = wrap(np.asarray(s.phi) - float(s.phi_ref) - cpg.limb_offset(legs))
  assert np.abs(err).max() < 1e-3, err


def test_a_strike_of_the_third_leg_resets_to_its_phase():
  """With three legs, leg 2's heel strike sets phi_ref to 4 pi / 3 + alpha (Eq. 14 at its phase)."""
  p = cpg.default_params((2, 2, 2), alpha=0.1, min_air=0.0)
  s = cpg.init_state(p, 1.0, contact=(False, False, False))
  s = cpg.cpg_step(p, s, jnp.array([False, False, True]), 0.5, 0.001)
  assert int(s.last_leg) == 2 and bool(s.strike[2])
  assert float(s.phi_ref) == pytest.approx(4 * np.pi / 3 + 0.1, abs=1e-5)


def test_the_pattern_holds_an_ankle_parallel_to_the_torso():
  """The demonstration's pattern for a leg of three joints: hip and knee as for the biped, the
  ankle knee - hip (foot parallel to the torso), d/dphi likewise; a fourth joint holds 0."""
  pp = controller.default_pattern()
  phi = jnp.array([0.3, 0.3, 0.3, 2.0, 2.0, 2.0, 2.0])
  q, dq = controller.pattern(pp, phi, (3, 4))
  q2, dq2 = controller.pattern(pp, jnp.array([0.3, 0.3, 2.0, 2.0]), (2, 2))
  np.testing.assert_allclose(np.asarray(q)[[0, 1, 3, 4]], q2, atol=1e-7)
  np.testing.assert_allclose(np.asarray(q)[[2, 5]], [q2[1] - q2[0], q2[3] - q2[2]], atol=1e-7)
  np.testing.assert_allclose(np.asarray(dq)[[2, 5]], [dq2[1] - dq2[0], dq2[3] - dq2[2]], atol=1e-7)
  assert float(q[6]) == 0.0 and float(dq[6]) == 0.0


def test_gain_axes_set_every_legs_joint_of_their_role():
  kp, kd, _ = controller.default_gains(([1.0] * 6, [0.1] * 6, [4.0] * 6), (3, 3), hip_kp=30.0, knee_kd=0.5)
  assert np.asarray(kp).tolist() == [30.0, 1.0, 1.0, 30.0, 1.0, 1.0]
  assert np.asarray(kd).tolist() == pytest.approx([0.1, 0.5, 0.1, 0.1, 0.5, 0.1])
  with pytest.raises(ValueError, match="needs its own gains"):
    controller.default_gains(None, (3, 3))


def _biped7():
  c = card.load(str(BIPED7))
  path = card.runtime_model(c)
  m = biped.load_model(path)
  return c, path, m


def test_the_biped7_card_reaches_the_controller():
  """Its layout (3 joints per leg), gains and demonstration reach the controller; torques go to
  the actuators named as the joints (the MJCF lists the ankles' motors last)."""
  c, path, m = _biped7()
  ix = biped.Index.of(m)
  assert ix.legs == (3, 3) and len(ix.q) == 6
  assert [m.actuator(int(a)).name for a in ix.actuators] == list(c.joints)
  p = gait.model_params(m, path)
  assert p.cpg.legs == (3, 3) and p.dmp.w.shape[0] == 6
  np.testing.assert_allclose(np.asarray(p.kp), c.kp)
  assert float(p.cpg.omega0) == pytest.approx(c.cpg["omega0"])
  tau = jnp.arange(1.0, 7.0)
  ctrl = np.asarray(biped.ctrl_from_torque(ix, tau))
  for j, name in enumerate(c.joints):
    a = m.actuator(name)
    assert ctrl[a.id] == pytest.approx(float(tau[j]) / m.actuator_gear[a.id, 0])


def test_biped7_walks_tick_by_tick_in_mujoco_c():
  """A leg of three joints through the 1 kHz loop against MuJoCo C: it walks (sensor vector 17 =
  t, q 6, dq 6, contact 2, pitch, rate)."""
  from mjxwalk.hardware import loop, robots

  c, path, m = _biped7()
  p = gait.model_params(m, path)
  cs, qpos, qvel = gait.start(m, p)
  assert loop.sensor_size(p.cpg.legs) == 17
  robot = robots.MujocoRobot(qpos, qvel, model=path)
  safety = loop.for_robot(loop.Safety(), robot.joint_ranges())
  assert safety.joint_limits[2] == (-0.8, 0.8)  # the ankle's range in biped7.xml
  rep = loop.run(robot, p, cs, seconds=4.0, realtime=False, safety=safety)
  assert rep["stop_reason"] is None, rep["stop_reason"]
  assert not rep["fell"] and rep["steps"] >= 8, rep


def test_the_udp_link_refuses_another_layout():
  from mjxwalk.hardware import loop, robots

  _, path, m = _biped7()
  p = gait.model_params(m, path)
  cs, _, _ = gait.start(m, p)
  udp = robots.UdpRobot.__new__(robots.UdpRobot)  # its layout only: no socket
  with pytest.raises(loop.LinkError, match=r"carries joints per leg \(2, 2\)"):
    loop.run(udp, p, cs, seconds=0.01, realtime=False, safety=loop.for_robot(loop.Safety(), [(-3, 3)] * 6))


def test_a_compiled_program_takes_parameters_with_a_none_field():
  """A robot without posture feedback has ControllerParams.posture_gain None: no leaf. The
  compiled programs' argument layout (aot.laid_out) reads the shardings through the arguments'
  tree, so such parameters reach a jit-compiled sweep program (a Fig. 3 on one GPU fell here)."""
  from mjxwalk.base import aot

  p = controller.make_params(generator="pattern")
  assert p.posture_gain is None
  fn = jax.jit(lambda p, x: p.kp * x)
  call = aot.laid_out(fn.trace(p, jnp.float32(2.0)).lower().compile())
  np.testing.assert_allclose(np.asarray(call(p, jnp.float32(2.0))), 2.0 * np.asarray(p.kp))
