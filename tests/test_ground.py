"""Ground variants: the see-saw in MJX against MuJoCo C, friction patches, randomised grounds
against one-by-one runs, and clear errors for bad grounds."""

import jax
import mujoco
import numpy as np
import pytest

from mjxwalk.core import biped, rollout
from mjxwalk.engine import ground_sweep
from mjxwalk.robot import ground, walk

SEESAW_TOL = 5e-3  # max |qpos| difference, MJX vs C, over 0.4 s of replayed torques on the plate


def _on_plate(m):
  """A start with the hip over the see-saw's centre, raised onto the plate (7 mm)."""
  p = walk.default_params()
  cs, qpos, qvel = walk.start(m, p)
  ix = biped.Index.of(m)
  qpos[ix.root_x] += ground.SEESAW["x"] - 0.05
  qpos[ix.root_z] += ground.SEESAW["top_z"]
  return p, cs, qpos, qvel, ix


def test_seesaw_loads_and_mjx_matches_c():
  m = ground.load("seesaw")
  assert m.nq == 8 and m.joint("seesaw").range[1] == pytest.approx(ground.seesaw_tilt_limit(), rel=1e-6)
  p, cs, qpos, qvel, ix = _on_plate(m)
  mx, dx = rollout.put(m, qpos, qvel)
  _, _, _, tr = rollout.rollout(mx, ix, p, cs, dx, rollout.no_push(), n_steps=400, trace_every=1)
  tr = {k: np.asarray(v) for k, v in jax.device_get(tr).items()}
  d = mujoco.MjData(m)
  d.qpos[:], d.qvel[:] = qpos, qvel
  gear = np.array(ix.gear)
  qs, plate_contacts = [], 0
  plate = m.geom("seesaw").id
  for k in range(400):
    d.ctrl[:] = tr["tau"][k] / gear
    mujoco.mj_step(m, d)
    qs.append(d.qpos.copy())
    plate_contacts += sum(plate in (c.geom1, c.geom2) for c in d.contact[: d.ncon])
  tilt = m.jnt_qposadr[m.joint("seesaw").id]
  assert plate_contacts > 100  # the soles stood on the plate, not on the floor
  assert np.ptp(tr["qpos"][:, tilt]) > 1e-3  # and the plate tipped
  err = np.max(np.abs(np.array(qs) - tr["qpos"]))
  assert err < SEESAW_TOL, err


def test_patch_friction_is_the_contacts():
  """A sole standing on each patch gets that patch's friction (ground geoms have priority), and
  the contact's solref / solimp are the robot's own floor's (the default robot's differ from
  MuJoCo's defaults)."""
  m = ground.load("patches")
  flat = biped.load_model()
  floor = flat.geom("floor").id
  ix = biped.Index.of(m)
  p = walk.default_params()
  for surface, x0, x1 in ground.PATCHES:
    _, qpos, qvel = walk.start(m, p)
    qpos[ix.root_x] += 0.5 * (x0 + x1)
    qpos[ix.root_z] -= 0.002  # 1 mm into the ground
    d = mujoco.MjData(m)
    d.qpos[:] = qpos
    mujoco.mj_forward(m, d)
    assert d.ncon >= 1
    for c in d.contact[: d.ncon]:
      assert c.friction[0] == pytest.approx(ground.FRICTION[surface])
      assert np.allclose(c.solref, flat.geom_solref[floor]) and np.allclose(c.solimp, flat.geom_solimp[floor])
  assert not np.allclose(flat.geom_solref[floor], mujoco.MjModel.from_xml_string("<mujoco/>").opt.o_solref)


def test_slope_is_rotated_gravity():
  g = ground.load("slope", 3.0).opt.gravity
  np.testing.assert_allclose(np.linalg.norm(g), 9.81, rtol=1e-9)
  assert np.degrees(np.arctan2(-g[0], -g[2])) == pytest.approx(3.0)


@pytest.mark.parametrize(
  "kw, msg",
  [
    (dict(ground="ice"), "ground 'ice' is not allowed; allowed: flat, patches, slope, seesaw"),
    (dict(ground="slope", slope_deg=40.0), "slope_deg 40.0 is out of range"),
    (dict(ground="seesaw", slope_deg=2.0), "slope_deg 2.0 needs ground 'slope'"),
  ],
)
def test_bad_ground_is_named(kw, msg):
  with pytest.raises(ground.GroundError, match=msg.replace("(", r"\(")):
    ground.model_xml(**kw)


@pytest.mark.slow
def test_randomised_grounds_equal_one_by_one():
  """The vmapped friction/slope batch gives what each ground gives when built and run alone."""
  fr, sl = np.array([1.0, 0.15, 0.6]), np.array([0.0, -2.0, 3.0])
  got = ground_sweep.survival(fr, sl, seconds=2.0, conditions=("reset",), chunk=3)
  m0 = biped.load_model()
  ix = biped.Index.of(m0)
  p = walk.default_params()
  cs, qpos, qvel = walk.start(m0, p)
  for k in range(fr.size):
    m = biped.load_model()
    m.geom_friction[m.geom("floor").id, 0] = fr[k]
    m.opt.gravity[:] = ground.gravity(sl[k])
    mx, dx = rollout.put(m, qpos, qvel)
    sm = jax.device_get(
      rollout.rollout(mx, ix, p, cs, dx, rollout.no_push(), n_steps=2000, max_strikes=int(2.0 / 0.15) + 8)[0]
    )
    assert got["steps"][0, k] == sm.steps and got["fell"][0, k] == sm.fell
    if sm.fell:
      assert got["fall_time"][0, k] == pytest.approx(float(sm.fall_time), abs=2e-3)
  assert len(set(got["steps"][0].tolist()) | set(got["fell"][0].tolist())) > 1  # the grounds differ


@pytest.mark.parametrize(
  "argv, msg",
  [
    (["walk", "--ground", "seesaw", "--slope-deg", "2"], "slope_deg 2.0 needs ground 'slope'"),
    (["walk", "--ground", "slope", "--slope-deg", "30"], "slope_deg 30.0 is out of range"),
    (["ground-sweep", "--friction", "1.0,0.1", "--out", "X"], "--friction '1.0,0.1' must satisfy"),
    (["ground-sweep", "--slope-deg", "-4", "--out", "X"], "--slope-deg must be LOW,HIGH"),
    (["ground-sweep", "--samples", "0", "--out", "X"], "--samples 0 and --chunk 64 must be >= 1"),
  ],
)
def test_ground_cli_errors_are_named(tmp_path, capsys, argv, msg):
  from mjxwalk import cli

  argv = [str(tmp_path / a) if a == "X" else a for a in argv]
  assert cli.main(argv) == 2
  assert msg in capsys.readouterr().err
  assert not any(tmp_path.iterdir())  # nothing written


def test_survival_csv_rows_and_figure(tmp_path):
  """survival()'s result as CSV: one row per (condition, sample), falls with their time and cause,
  and the ground-sweep figure reads it back."""
  from mjxwalk import plots
  from mjxwalk.core import biped

  r = dict(
    conditions=("reset", "no_reset"),
    friction=np.array([0.2, 0.9], np.float32),
    slope_deg=np.array([-1.5, 2.0], np.float32),
    fell=np.array([[False, True], [True, False]]),
    steps=np.array([[40, 7], [3, 38]]),
    fall_time=np.array([[np.inf, 3.25], [1.5, np.inf]]),
    fall_cause=np.array([[0, 1], [2, 0]]),
  )
  path = tmp_path / "g.csv"
  ground_sweep.write_survival_csv(str(path), r)
  lines = path.read_text().splitlines()
  assert lines[0] == "sample,friction,slope_deg,condition,survived,steps,fall_time_s,fall_cause"
  assert lines[1] == f"0,0.2000,-1.5000,reset,True,40,,{biped.FALL_CAUSES[0]}"
  assert lines[2] == f"1,0.9000,2.0000,reset,False,7,3.250,{biped.FALL_CAUSES[1]}"
  assert lines[3] == f"0,0.2000,-1.5000,no_reset,False,3,1.500,{biped.FALL_CAUSES[2]}"
  assert len(lines) == 5 and not list(tmp_path.glob("*.tmp")) and not list(tmp_path.glob(".*.tmp"))
  plots.ground_sweep_figure(str(path), str(tmp_path / "g.png"))
  assert (tmp_path / "g.png").stat().st_size > 10_000
