"""Model variants (variants.py): each value lands in the model MuJoCo C compiles, a batched variant
steps as the same variant alone, MJX on a variant matches MuJoCo C, and the push's moment arm."""

import json
import os

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest

from mjxwalk.base import spec
from mjxwalk.core import biped, rollout
from mjxwalk.engine import sweep
from mjxwalk.robot import gait, variants

VALUES = dict(
  torso_com_z=0.06,
  torso_iyy=0.02,
  push_z=0.12,
  sole_radius=0.05,
  hip_armature=0.006,
  knee_armature=0.001,
  joint_damping=0.05,
  contact_timeconst=0.01,
  contact_dampratio=0.7,
  contact_dmin=0.8,
  contact_dmax=0.97,
  friction=0.6,
  hip_torque=3.0,
  knee_torque=2.5,
)


def test_every_value_lands_in_the_compiled_model():
  m = variants.load(VALUES)
  base = variants.load({})
  floor, sole = m.geom("floor").id, m.geom("lsole").id
  dof = lambda j: m.jnt_dofadr[m.joint(j).id]
  assert m.body("torso").ipos[2] == pytest.approx(0.06)
  assert m.body("torso").inertia[1] == pytest.approx(0.02)
  assert m.site("push").pos[2] == pytest.approx(0.12)
  assert m.geom_size[sole, 0] == pytest.approx(0.05) and m.geom_size[m.geom("rsole").id, 0] == pytest.approx(0.05)
  assert m.dof_armature[dof("rhip")] == pytest.approx(0.006) and m.dof_armature[dof("lknee")] == pytest.approx(0.001)
  assert m.dof_damping[dof("rknee")] == pytest.approx(0.05) and m.dof_damping[dof("rootx")] == 0.0
  for g in (floor, sole):
    assert np.allclose(m.geom_solref[g], [0.01, 0.7]) and np.allclose(m.geom_solimp[g, :2], [0.8, 0.97])
  assert m.geom_friction[floor, 0] == pytest.approx(0.6)
  assert m.actuator_ctrlrange[m.actuator("lknee").id, 1] == pytest.approx(1.25)  # gear 2
  assert m.actuator_ctrlrange[m.actuator("rhip").id, 1] == pytest.approx(3.0)
  # derived by MuJoCo C, consistent with the change: a lighter knee rotor, a larger sole
  assert m.dof_invweight0[dof("lknee")] != base.dof_invweight0[dof("lknee")]
  assert m.geom_rbound[sole] == pytest.approx(0.05)
  assert variants.shipped("biped.xml")["sole_radius"] == pytest.approx(0.04)


@pytest.mark.parametrize(
  "values, word",
  [
    ({"torso_mass": 1.0}, "not a model axis"),
    ({"friction": 9.0}, "out of range"),
    ({"contact_dmin": 0.99, "contact_dmax": 0.9}, "must be <="),
    ({"torso_iyy": 0.001}, "allowed: 0.002 .. 0.1"),
  ],
)
def test_bad_values_name_the_field(values, word):
  with pytest.raises(variants.VariantError, match=word):
    variants.model_xml(values)


def test_model_table_in_a_config():
  doc = dict(grid=dict(force_N=[1.0], phase_rad=[1.0]), model=dict(torso_com_z=[0.0, 0.05], file="biped.xml"))
  sp = spec.parse(doc, "c.toml")
  assert [v for _, v in sp.gaits()][:2] == [{"torso_com_z": 0.0}, {"torso_com_z": 0.05}]
  assert sp.split({"K0": 0.1, "torso_com_z": 0.05}) == ({"K0": 0.1}, {"torso_com_z": 0.05})
  with pytest.raises(spec.SpecError, match=r"c.toml: unknown key 'model.mass'"):
    spec.parse(dict(doc, model=dict(mass=[1.0])), "c.toml")
  with pytest.raises(spec.SpecError, match=r"model.sole_radius value 0.5 is out of range"):
    spec.parse(dict(doc, model=dict(sole_radius=[0.5])), "c.toml")
  with pytest.raises(spec.SpecError, match=r"model.file value 'x.xml' is not allowed"):
    spec.parse(dict(doc, model=dict(file="x.xml")), "c.toml")
  assert sweep.spec_hash(sp) != sweep.spec_hash(spec.parse(dict(doc, model={}), "c.toml"))


def _walk_variants(values_list, n_steps=400):
  """(qpos after n_steps of each variant batched in one vmap, and each alone), walking from each
  variant's own default start with a 6 N push at 0.1 s."""
  models = [variants.load(v) for v in values_list]
  p = gait.default_params()
  mb, cs, d = gait.gait_starts(models[0], [p] * len(models), models)
  ix = biped.Index.of(models[0])
  push = rollout.Push(force=jnp.asarray(6.0), t_start=jnp.asarray(0.1), duration=jnp.asarray(0.1))
  run = lambda mx, cs, d, **k: rollout.rollout(mx, ix, p, cs, d, push, n_steps=n_steps, **k)[2].qpos
  batched = jax.vmap(lambda v, cs, d: run(variants.model_of(mb, v), cs, d))(mb.values, cs, d)
  # alone: the program test_variant_push_matches_mujoco_c compiles (400 traced steps)
  one = lambda g, m: run(rollout.put_model(m), gait.tree_index(cs, g), gait.tree_index(d, g), trace_every=1)
  alone = [one(g, m) for g, m in enumerate(models)]
  return np.asarray(batched), np.stack([np.asarray(a) for a in alone])


@pytest.mark.slow  # 56 s on 2 cores; the default set keeps the vmap-against-a-loop check in test_rollout
def test_batched_variants_step_as_each_alone():
  vals = [{}, {"torso_com_z": 0.05, "push_z": 0.1}, {"sole_radius": 0.05, "knee_armature": 0.001, "friction": 0.7}]
  batched, alone = _walk_variants(vals)
  assert np.max(np.abs(batched - alone)) < 1e-4  # float32 rounding over 0.4 s of walking
  assert np.max(np.abs(alone[1] - alone[0])) > 1e-3  # and the variants do differ


def test_variant_push_matches_mujoco_c():
  """MJX on a variant (centre of mass above the hip, push point higher still) against MuJoCo C
  given the same torques and the push as a force at the push site (mj_applyFT)."""
  m = variants.load({"torso_com_z": 0.05, "push_z": 0.15, "hip_armature": 0.004})
  ix = biped.Index.of(m)
  p = gait.default_params()
  cs, qpos, qvel = gait.start(m, p)
  mx, dx = rollout.put(m, qpos, qvel)
  push = rollout.Push(force=jnp.asarray(8.0), t_start=jnp.asarray(0.0), duration=jnp.asarray(1.0))
  # 400 traced steps: the program test_batched_variants_step_as_each_alone compiles for one variant
  sm, _, _, tr = rollout.rollout(mx, ix, p, cs, dx, push, n_steps=400, trace_every=1)
  tr = jax.device_get(tr)
  d = mujoco.MjData(m)
  d.qpos[:], d.qvel[:] = qpos, qvel
  for k in range(150):
    d.ctrl[:] = np.asarray(tr["tau"][k]) / np.asarray(ix.gear)
    d.qfrc_applied[:] = 0
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)  # mj_applyFT's Jacobian needs the subtree centres of mass
    mujoco.mj_applyFT(
      m, d, np.array([8.0, 0, 0]), np.zeros(3), d.site_xpos[ix.push_site], ix.torso_body, d.qfrc_applied
    )
    mujoco.mj_step(m, d)
    assert np.allclose(d.qpos, tr["qpos"][k], atol=2e-4), k
  assert abs(float(tr["pitch"][-1]) - float(tr["pitch"][0])) > 1e-2  # the push's moment pitches the torso


@pytest.mark.slow
def test_a_batched_variant_sweeps_as_it_does_alone(tmp_path):
  """The sweep engine's variants (settle and kernel): two variants batched give, for the second,
  the outcomes it gives swept alone."""
  doc = dict(
    protocol=dict(settle_s=3.0, steps_after=4, horizon_s=4.0, chunk=8, window_s=0.5),
    grid=dict(force_N=dict(forward=[4.0, 30.0], backward=[2.0, 8.0]), phase_rad=[1.5, 5.0], condition=["reset"]),
  )
  both = sweep.run(spec.parse(dict(doc, model=dict(torso_com_z=[0.0, 0.05])), "b"), str(tmp_path / "b"), progress=False)
  one = sweep.run(spec.parse(dict(doc, model=dict(torso_com_z=[0.05])), "o"), str(tmp_path / "o"), progress=False)
  assert both["status"] == one["status"] == "done"
  tol_b = [line for line in open(tmp_path / "b" / "tolerance.csv").read().splitlines() if "torso_com_z=0.05" in line]
  tol_o = [line for line in open(tmp_path / "o" / "tolerance.csv").read().splitlines()[1:]]
  assert len(tol_b) == 4 and tol_b == tol_o  # 2 phases x 2 directions


def test_controller_values_travel_with_the_model(tmp_path):
  """An MJCF's <custom><numeric name="mjxwalk:..."> values are the controller's defaults on that
  model: in a walk's params (under the caller's own), and in a sweep's spec as one-valued axes."""
  path = tmp_path / "carried.xml"
  path.write_text(variants.model_xml({"friction": 0.7}, "biped.xml", {"kappa_ref": 10.0, "hip_kp": 20.0}))
  m = biped.load_model(str(path))
  assert biped.controller_values(m) == {"kappa_ref": 10.0, "hip_kp": 20.0}
  assert biped.controller_values(biped.load_model("biped.xml")) == {}
  p = gait.model_params(m, str(path), reset=0.0, kappa_ref=5.0)
  assert float(p.cpg.kappa_ref) == 5.0 and float(p.kp[0]) == float(p.kp[2]) == 20.0 and float(p.cpg.reset) == 0.0
  assert float(gait.model_params(m, str(path)).cpg.kappa_ref) == 10.0
  grid = {"force_N": [1.0], "phase_rad": [0.5], "duration_s": [0.1]}
  doc = {"name": "t", "grid": grid, "params": {"kappa_ref": [40.0]}}
  sp = gait.with_model(spec.parse(doc), str(path))
  assert sp.params == {"kappa_ref": (40.0,), "hip_kp": (20.0,)} and sp.model_file == str(path)
  _, plist = gait.gait_params(sp)
  assert [float(q.kp[0]) for q in plist] == [20.0, 20.0] and float(plist[0].cpg.kappa_ref) == 40.0
  assert sweep.spec_hash(sp) != sweep.spec_hash(gait.with_model(spec.parse(doc)))
  # written again, the model's numerics are replaced, not added to
  again = variants.model_xml({}, str(path), {"kappa_ref": 12.0})
  assert again.count("mjxwalk:") == 1 and biped.controller_values(mujoco.MjModel.from_xml_string(again)) == {
    "kappa_ref": 12.0
  }


@pytest.mark.parametrize(
  "numeric, word",
  [
    ('name="mjxwalk:bogus" data="1"', "not a controller parameter"),
    ('name="mjxwalk:kappa_ref" data="-3"', "0 .. 1000"),
  ],
)
def test_a_bad_carried_value_is_named(tmp_path, numeric, word):
  text = (
    open(biped.model_path("biped.xml"))
    .read()
    .replace("<worldbody>", f"<custom><numeric {numeric}/></custom><worldbody>", 1)
  )
  path = tmp_path / "bad.xml"
  path.write_text(text)
  with pytest.raises(spec.SpecError, match=word) as e:
    biped.controller_values(biped.load_model(str(path)), "bad.xml")
  assert "bad.xml: custom numeric 'mjxwalk:" in str(e.value)


def test_the_fitted_robot_is_the_searchs_best_with_kappa_ref_16():
  """biped_fitted.xml (--model fitted) is robots/biped5/fitted_search's best, its kappa_ref raised to 16:
  the calibrated robot but for the searched physical axes, and the controller values it carries."""
  doc = json.load(open(os.path.join(os.path.dirname(__file__), "data", "calibration_k0", "search.json")))
  cal, fit = variants.shipped("biped_calibrated.xml"), variants.shipped(spec.MODELS["fitted"])
  moved = {k for k in cal if not np.isclose(cal[k], fit[k], rtol=1e-6)}
  assert moved == set(doc["model_values"]) == {"push_z", "sole_radius", "torso_iyy"}
  for k, v in doc["model_values"].items():
    assert np.isclose(fit[k], v, rtol=1e-6), k
  carried = biped.controller_values(biped.load_model(spec.MODELS["fitted"]), "biped_fitted.xml")
  assert carried == pytest.approx({**doc["controller_values"], "kappa_ref": 16.0}, rel=1e-6)
  assert doc["controller_values"]["kappa_ref"] != 16.0


def test_the_fitted_mjcf_is_what_mjxwalk_model_writes(tmp_path, capsys):
  """biped_fitted.xml, byte for byte, is `mjxwalk model --search robots/biped5/fitted_search --set
  kappa_ref=16` (the command scripts/cpu_figures.sh runs)."""
  from mjxwalk import cli

  out, root = tmp_path / "fitted.xml", os.path.join(os.path.dirname(__file__), "..")
  search = os.path.relpath(os.path.join(root, "tests", "data", "calibration_k0"))  # robots/biped5/fitted_search's files
  code = cli.main(["model", "--search", search, "--set", "kappa_ref=16", "--out", str(out)])
  assert code == 0, capsys.readouterr().err
  written = out.read_text(encoding="utf-8").replace(search, "robots/biped5/fitted_search")
  with open(biped.model_path(spec.MODELS["fitted"]), encoding="utf-8") as f:
    assert written == f.read()


def test_mjxwalk_model_sets_axes_and_controller_values(tmp_path, capsys):
  """--from ROBOT --set NAME=V: the MJCF compiles to the robot with the model axis and the carried
  controller value changed, and nothing else."""
  from mjxwalk import cli

  out = tmp_path / "v.xml"
  code = cli.main(["model", "--from", "fitted", "--set", "torso_com_z=-0.1", "--set", "K0=0.2", "--out", str(out)])
  assert code == 0, capsys.readouterr().err
  m, fit = mujoco.MjModel.from_xml_path(str(out)), biped.load_model(spec.MODELS["fitted"])
  assert m.body("torso").ipos[2] == pytest.approx(-0.1)
  assert np.allclose(m.body_mass, fit.body_mass) and np.allclose(m.geom_size, fit.geom_size)
  carried = biped.controller_values(fit, "fitted")
  assert biped.controller_values(m, "v.xml") == pytest.approx({**carried, "K0": 0.2}, rel=1e-6)


@pytest.mark.parametrize(
  "args, says",
  [
    (["--set", "nose_length=1"], "--set 'nose_length=1': expected NAME=V, NAME a model axis"),
    (["--set", "kappa_ref=ten"], "--set kappa_ref: value 'ten' is not a number"),
    (["--set", "kappa_ref=1e9"], "kappa_ref=1000000000.0 is not a controller parameter within its range"),
    (["--set", "torso_iyy=5"], "model.torso_iyy value 5.0 is out of range; allowed:"),
    (["--search", "no/such/folder"], "--search no/such/folder: not a finished calibrate folder"),
  ],
)
def test_mjxwalk_model_bad_input_exits_2_and_writes_nothing(tmp_path, capsys, args, says):
  from mjxwalk import cli

  out = tmp_path / "v.xml"
  assert cli.main(["model", *args, "--out", str(out)]) == 2
  assert says in capsys.readouterr().err
  assert not out.exists()


def test_a_model_file_walks_as_the_variant_it_was_written_from(tmp_path, capsys):
  """--model FILE: the MJCF `mjxwalk model` wrote loads (biped.load_model of its path) as MuJoCo C
  compiles the same variant of the fitted robot, field for field, and carries the same controller values."""
  from mjxwalk import cli

  out = tmp_path / "v.xml"
  assert cli.main(["model", "--from", "fitted", "--set", "torso_com_z=-0.1", "--out", str(out)]) == 0
  got, want = biped.load_model(str(out)), variants.load({"torso_com_z": -0.1}, spec.MODELS["fitted"])
  fields = ("body_mass", "body_ipos", "body_inertia", "body_invweight0", "geom_size", "geom_solref", "dof_armature")
  for field in fields:
    assert np.array_equal(getattr(got, field), getattr(want, field)), field
  fitted = biped.controller_values(biped.load_model(spec.MODELS["fitted"]), "fitted")
  assert biped.controller_values(got, "v.xml") == fitted
  assert variants.shipped(str(out))["torso_com_z"] == pytest.approx(-0.1)


def test_the_sweep_identity_of_a_model_file_is_its_content(tmp_path, capsys):
  """A sweep on an MJCF file of one's own is identified by the file's content: the same file moved
  keeps the hash, an edited one changes it; a shipped robot keeps the hash its committed folder has."""
  from mjxwalk import cli

  root = os.path.join(os.path.dirname(__file__), "..")
  sp = spec.load(os.path.join(root, "sweeps", "fig3_paper_cpu.toml"))
  with open(os.path.join(root, "tests", "data", "spec_hashes.json")) as f:  # the committed folder's identity
    committed = json.load(f)["fig3_paper_cpu"]
  assert (
    sweep.spec_hash(gait.with_model(sp, spec.MODELS["fitted"])) == committed == sweep.spec_hash(gait.with_model(sp))
  )
  a, b = tmp_path / "a.xml", tmp_path / "sub" / "b.xml"
  assert cli.main(["model", "--from", "fitted", "--out", str(a)]) == 0
  b.parent.mkdir()
  b.write_bytes(a.read_bytes())
  h = lambda p: sweep.spec_hash(gait.with_model(sp, str(p)))
  assert h(a) == h(b) != sweep.spec_hash(gait.with_model(sp, spec.MODELS["fitted"]))
  b.write_text(a.read_text().replace('name="torso"', 'name="torso" ') + " ")
  assert h(a) != h(b)


@pytest.mark.parametrize(
  "model, says",
  [
    ("no/such.xml", "'no/such.xml' is neither a robot (fitted, nominal) nor an MJCF file"),
    ("tiny.toml", "is neither a robot"),
    ("bad.xml", "bad.xml: not an MJCF of mjxwalk's biped"),
  ],
)
def test_a_bad_model_file_is_a_usage_error(tmp_path, capsys, monkeypatch, model, says):
  from mjxwalk import cli

  monkeypatch.chdir(tmp_path)
  (tmp_path / "bad.xml").write_text("<mujoco/>")
  (tmp_path / "tiny.toml").write_text("")
  with pytest.raises(SystemExit) as e:
    cli.main(["walk", "--model", model])
  assert e.value.code == 2 and says in capsys.readouterr().err
