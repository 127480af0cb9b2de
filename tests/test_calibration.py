"""The calibration search: its loss on known numbers, the unit box, and a tiny search through the
command (a few candidates on a few cases), resumed without evaluating again."""

import json
import math
import os

import mujoco
import numpy as np
import pytest

from mjxwalk import cli
from mjxwalk.base import paper, spec
from mjxwalk.cli import calibrate
from mjxwalk.core import biped
from mjxwalk.search import calibration, scoring

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TINY = os.path.join(ROOT, "sweeps", "calibrate_tiny.toml")


def _paper_metrics(n=1):
  one = lambda v: np.full(n, float(v))
  t = paper.TOLERANCE
  return dict(
    reset_forward=one(t["reset"]["forward"]),
    reset_backward=one(t["reset"]["backward"]),
    no_reset_forward=one(t["no_reset"]["forward"]),
    no_reset_backward=one(t["no_reset"]["backward"]),
    forward_ratio=one(9.1 / 2.2),
    peak_rad=one(1.1),
    trough_rad=one(2.7),
    fig4_reset_fell=one(0),
    fig4_no_reset_fell=one(1),
    fig5_reset_fell=one(0),
    fig5_no_reset_fell=one(1),
    fig5_margin_N=one(2.5),
    period_s=one(0.5),  # alpha = 0's period: reported, not scored
    robot_period_s=one(0.37),
    steady=one(1),
  )


def test_loss_is_zero_at_the_papers_numbers_and_grows_as_stated():
  mt = _paper_metrics()
  assert calibration.loss_terms(mt)["loss"][0] == pytest.approx(0.0, abs=1e-12)
  off = dict(mt, reset_forward=mt["reset_forward"] * 1.3)  # 30 % over the paper's mean
  assert calibration.loss_terms(off)["loss"][0] == pytest.approx(math.log(1.3) ** 2, rel=1e-9)
  wrong = dict(mt, fig4_no_reset_fell=np.zeros(1))  # Fig. 4's push survived without reset
  assert calibration.loss_terms(wrong)["loss"][0] == pytest.approx(0.5)
  late = dict(mt, peak_rad=np.array([1.1 + math.pi]))  # the peak half a cycle away
  assert calibration.loss_terms(late)["phases"][0] == pytest.approx(0.25)
  slow = dict(mt, robot_period_s=np.array([0.37 * 1.2]))  # the robot's setting steps 20 % slower
  assert calibration.loss_terms(slow)["loss"][0] == pytest.approx(math.log(1.2) ** 2, rel=1e-9)
  fallen = dict(mt, steady=np.zeros(1))
  assert calibration.loss_terms(fallen)["loss"][0] == calibration.NO_GAIT
  no_robot_gait = dict(mt, robot_period_s=np.full(1, np.nan))  # falls at the robot's alpha = 0.8
  assert calibration.loss_terms(no_robot_gait)["loss"][0] == pytest.approx(calibration.NO_ROBOT_GAIT)
  far = {k: v * 20 if k.endswith(("forward", "backward")) else v for k, v in mt.items()}  # 20x the paper's
  assert 10 < calibration.loss_terms(far)["loss"][0] < calibration.NO_GAIT  # still ranked above a fall


def test_unit_box_round_trip():
  axes = {"torso_com_z": (-0.05, 0.25), "friction": (0.3, 1.5)}
  vals = calibration.decode([[0.5, 0.25], [2.0, -1.0]], axes)
  assert vals[0] == pytest.approx({"friction": 0.9, "torso_com_z": 0.025})
  assert vals[1] == pytest.approx({"friction": 1.5, "torso_com_z": -0.05})  # clipped into the box
  np.testing.assert_allclose(calibration.encode(vals[0], axes), [0.5, 0.25])


def test_midpoint_tolerance_is_the_centre_of_the_bracketing_step():
  """Thresholds 2.4, 0.3 and above the grid on forces (1, 2, 3, 4): the largest tolerated force
  gives 2, 0 and 4; the midpoint of the step that brackets each 2.5, 0.5 and 4 (the top bounds a
  threshold the grid does not reach); calibration's protocol asks for the midpoint."""
  forces = np.array([1.0, 2.0, 3.0, 4.0])
  fell = forces[None, :] > np.array([2.4, 0.3, 9.0])[:, None]
  np.testing.assert_allclose(scoring.tolerances(fell, forces), [2.0, 0.0, 4.0])
  np.testing.assert_allclose(scoring.tolerances(fell, forces, midpoint=True), [2.5, 0.5, 4.0])
  assert calibration.protocol(spec.load(TINY)).midpoint


def test_rescore_ranks_the_best_by_the_mean_of_both_scores(monkeypatch):
  """Two walking rows (losses 1.0 and 1.2) and a fall: scored again, the first comes out 3x the
  paper's reset forward mean (loss ln(3)^2) and the second at the paper's numbers (0), so the
  second ranks first by the mean (0.6 against 1.10); the fall is not scored again; the batch is
  padded to pad_to, its phases shift-ed."""
  rows = [
    dict(gen=0, index=i, fitness=f, values={"torso_com_z": v})
    for i, (f, v) in enumerate([(1.0, 0.1), (1.2, 0.2), (calibration.NO_GAIT, 0.3)])
  ]
  seen = []

  def fake_evaluate(values, proto, base, chunk, name, scorer="grid", solver="fast"):
    seen.append([v["torso_com_z"] for v in values] + list(proto.phases) + [solver])
    mt = _paper_metrics(len(values))
    mt["reset_forward"][0] *= 3.0
    return mt

  monkeypatch.setattr(calibration, "evaluate", fake_evaluate)
  out = calibration.rescore(rows, 5, scoring.Protocol(phases=(1.0, 2.5)), pad_to=4, shift=0.25, solver="default")
  assert seen == [[0.1, 0.2, 0.1, 0.1, 1.25, 2.75, "default"]]
  assert [(r["index"], r["rescored"]) for r in out] == [
    (1, pytest.approx(0.0, abs=1e-12)),
    (0, pytest.approx(math.log(3) ** 2)),
  ]
  assert out[0]["mean_loss"] == pytest.approx(0.6) and out[1]["mean_loss"] == pytest.approx(
    0.5 * (1 + math.log(3) ** 2)
  )


def test_search_config_errors_name_the_field(tmp_path):
  base = open(TINY, encoding="utf-8").read()
  bad = tmp_path / "bad.toml"
  bad.write_text(base.replace("push_z = [-0.05, 0.3]", "push_z = [0.3, -0.05]"))
  with pytest.raises(spec.SpecError, match=r"search.axes.push_z must have lo < hi"):
    spec.load(str(bad))
  bad.write_text(base.replace("push_z = [-0.05, 0.3]", "mass = [1, 2]"))
  with pytest.raises(spec.SpecError, match=r"unknown key 'search.axes.mass'"):
    spec.load(str(bad))
  bad.write_text(base.replace("population = 2", "population = 1"))
  with pytest.raises(spec.SpecError, match=r"search.population must be >= 2"):
    spec.load(str(bad))


@pytest.mark.parametrize(
  "rescore",
  [
    # about 2 min on 2 cores, so in the slow set: the default set keeps the command's pieces (the
    # loss, the unit box, the rescore's ranking, the config's errors, the scorers) in the tests here
    pytest.param("0", marks=pytest.mark.slow),  # without the rescore (its phases, shifted, are another compile)
    pytest.param(None, marks=pytest.mark.slow),  # the command's default rescore, wired into search.json
  ],
)
def test_tiny_calibration_through_the_command(tmp_path, capsys, monkeypatch, rescore):
  out = str(tmp_path / "cal")
  extra = [] if rescore is None else ["--rescore", rescore]
  assert cli.main(["calibrate", TINY, "--out", out, "--quiet", "--no-sensitivity", "--chunk", "48", *extra]) == 0
  rows = calibrate.read_rows(os.path.join(out, "candidates.csv"), spec.load(TINY).search["axes"])
  assert len(rows) == 2 and {r["index"] for r in rows} == {0, 1}
  doc = json.load(open(os.path.join(out, "search.json")))
  assert doc["status"] == "done" and doc["candidates"] == 2
  again = doc["rescored"]
  if rescore is None:  # both candidates scored again (the default 4, as many as there are)
    assert len(again) == 2 and again[0]["mean_loss"] <= again[1]["mean_loss"]
    assert all(r["mean_loss"] == pytest.approx(0.5 * (r["fitness"] + r["rescored"])) for r in again)
    assert (doc["best"]["gen"], doc["best"]["index"]) == (again[0]["gen"], again[0]["index"])
  else:  # none scored again: the best is the lowest loss
    assert again == [] and doc["best"]["fitness"] == min(r["fitness"] for r in rows)
  for r in rows:  # each row's loss is its terms' sum, recomputed from its metrics
    mt = {k: np.array([r[k]]) for k in calibration.METRICS}
    assert r["fitness"] == pytest.approx(float(calibration.loss_terms(mt)["loss"][0]), rel=1e-9)
    assert -0.05 <= r["values"]["torso_com_z"] <= 0.25
  assert doc["controller_values"] == {"omega0": doc["best"]["values"]["omega0"]}
  assert 5.0 <= doc["controller_values"]["omega0"] <= 6.5 and "omega0" not in doc["model_values"]
  m = mujoco.MjModel.from_xml_path(os.path.join(out, "biped_calibrated.xml"))  # the best, as an MJCF
  carried = biped.controller_values(m)  # its controller value, carried as the MJCF's numeric
  assert carried == {"omega0": pytest.approx(doc["best"]["values"]["omega0"], rel=1e-8)}
  assert m.body("torso").ipos[2] == pytest.approx(doc["best"]["values"]["torso_com_z"], abs=1e-8)
  assert m.site("push").pos[2] == pytest.approx(doc["best"]["values"]["push_z"], abs=1e-8)
  assert os.path.getsize(os.path.join(out, "search.png")) > 10000
  redrawn = str(tmp_path / "again.png")
  assert cli.main(["figure", "calibration", out, "--out", redrawn]) == 0 and os.path.getsize(redrawn) > 10000
  # a second run refuses the folder; a resumed one replays the table without evaluating
  assert cli.main(["calibrate", TINY, "--out", out, "--quiet", "--no-sensitivity"]) == 2
  assert "pass --resume" in capsys.readouterr().err

  def no_evaluate(*a, **k):
    raise AssertionError("a resumed, finished search evaluated a candidate")

  monkeypatch.setattr(calibration, "evaluate", no_evaluate)
  args = ["calibrate", TINY, "--out", out, "--quiet", "--no-sensitivity", "--resume", "--rescore", "0"]
  assert cli.main(args) == 0
  resumed = json.load(open(os.path.join(out, "search.json")))
  assert resumed["best"]["fitness"] == min(r["fitness"] for r in rows)
  assert resumed["cost"]["search_s"] >= doc["cost"]["search_s"] > 0  # the first run's seconds carried on


@pytest.mark.slow  # 1 min; the tiny search in the default set runs this path
def test_walk_only_gaits_are_not_pushed_and_leave_the_pushed_ones_unchanged():
  """evaluate_gaits(pushed=1): the first gait scored as when both are pushed, the second only walked
  (its period as when pushed too, no tolerances), here the robot's alpha = 0.8 beside alpha = 0."""
  from mjxwalk.robot import gait
  from mjxwalk.search import scoring

  proto = scoring.Protocol(
    phases=(1.1, 3.9), forward=(2.0, 30.0), backward=(1.0, 14.0), settle_s=3.0, after_s=1.5, extra=((2.0, -2.0),)
  )
  with gait.on_host():
    plist = [gait.default_params(), gait.default_params(**calibration.ROBOT)]
  both = scoring.evaluate_gaits(plist, proto, chunk=16, name="biped.xml")  # the nominal robot: the windows are its
  one = scoring.evaluate_gaits(plist, proto, chunk=16, name="biped.xml", pushed=1)
  for k in ("forward", "backward", "visited", "extra_fell"):
    np.testing.assert_array_equal(one[k][0], both[k][0])
  assert both["visited"][0].all() and both["forward"][0, 0] >= 2.0  # a real push was tolerated
  assert not one["visited"][1].any() and np.isnan(one["forward"][1]).all() and one["extra_fell"][1].all()
  np.testing.assert_array_equal(one["steady"], both["steady"])
  np.testing.assert_allclose(one["period_s"], both["period_s"], rtol=0, atol=0)
  assert 0.2 < one["period_s"][1] < one["period_s"][0] < 0.6  # alpha = 0.8 steps faster (docs/calibration.md)


def test_slices_move_one_axis_at_a_time_over_its_box(monkeypatch):
  """k values evenly over each axis's box, the others at the best's, padded to pad_to; the loss of
  a point at the paper's numbers is 0."""
  seen = []

  def fake_evaluate(values, proto, base, chunk, name, scorer="grid"):
    seen.append(values)
    return _paper_metrics(len(values))

  monkeypatch.setattr(calibration, "evaluate", fake_evaluate)
  axes = {"push_z": (0.2, 0.4), "torso_com_z": (-0.1, 0.1)}
  best = {"push_z": 0.3, "torso_com_z": 0.05}
  rows = calibration.slices(best, axes, scoring.Protocol(), k=3, pad_to=4, scorer="bisect")
  assert [(r["axis"], r["value"]) for r in rows] == [
    ("push_z", 0.2), ("push_z", pytest.approx(0.3)), ("push_z", 0.4),
    ("torso_com_z", -0.1), ("torso_com_z", 0.0), ("torso_com_z", 0.1),
  ]  # fmt: skip
  assert len(seen[0]) == 8 and seen[0][0] == {"push_z": 0.2, "torso_com_z": 0.05} and seen[0][6:] == [best, best]
  assert all(r["loss"] == pytest.approx(0.0, abs=1e-12) for r in rows)


def test_the_rescoring_solver_is_mujocos_own_or_the_searchs():
  """evaluate's solvers: "fast" the searches' (scoring.SOLVER), "default" the model's own options,
  as the paper-resolution sweeps run it; another name is refused before any work."""
  from mjxwalk.core import biped
  from mjxwalk.robot import variants

  assert calibration.SOLVERS == dict(fast=scoring.SOLVER, default={})
  own, fast = variants.load({}, biped.DEFAULT_MODEL), variants.load({}, biped.DEFAULT_MODEL, **scoring.SOLVER)
  assert own.opt.iterations == biped.load_model(biped.DEFAULT_MODEL).opt.iterations != fast.opt.iterations
  with pytest.raises(ValueError, match="solver: 'exact' is not one of fast, default"):
    calibration.evaluate([{}], scoring.Protocol(), solver="exact")


def test_the_warm_scorer_starts_each_generation_from_the_last_ones_median(monkeypatch):
  """scorer "bisect-warm": the first generation is bisected without a guess; each later one from
  the median, per condition and line, of the tolerances of the previous generation's walking
  candidates (calibration.line_guess), kept in `warm` as a resumed search reads it."""
  import dataclasses

  seen = []

  def fake_evaluate(values, proto, base, chunk, name, scorer="grid", guess=None):
    n, k = len(values), len(seen)
    seen.append((scorer, guess))
    mt = _paper_metrics(n)
    mt["steady"] = np.array([1.0] * (n - 1) + [0.0])  # the last candidate does not walk
    fwd = np.arange(2 * n * 2, dtype=float).reshape(2 * n, 2) + 10 * k
    fwd[n - 1] = fwd[2 * n - 1] = 1e3  # the non-walking candidate's lines: left out of the median
    mt["scored"] = dict(forward=fwd, backward=-fwd)
    return mt

  monkeypatch.setattr(calibration, "evaluate", fake_evaluate)
  sp = spec.load(TINY)
  sp = dataclasses.replace(sp, search=dict(sp.search, population=4, generations=2, scorer="bisect-warm"))
  warm = {}
  calibration.search(sp, warm=warm)
  assert [s for s, _ in seen] == ["bisect-warm"] * 2 and seen[0][1] is None
  n, g_f, g_b = 4, *seen[1][1]
  gen0 = np.arange(16, dtype=float).reshape(8, 2)
  np.testing.assert_array_equal(g_f[:n], np.repeat(np.median(gen0[:3], axis=0)[None], n, axis=0))  # reset
  np.testing.assert_array_equal(g_f[n:], np.repeat(np.median(gen0[4:7], axis=0)[None], n, axis=0))  # no reset
  np.testing.assert_array_equal(g_b, -g_f)
  assert warm["guess"][0][0] == list(np.median(gen0[:3], axis=0) + 10)  # the second generation's, for a resume


@pytest.mark.slow  # 1 min
def test_a_group_that_cannot_walk_is_not_pushed():
  """bisection.evaluate_gaits(groups=...): a gait grouped with one that falls in its settle (here a
  frequency it cannot walk at) runs none of its pushes; ungrouped, the same gait is scored."""
  from mjxwalk.robot import gait
  from mjxwalk.search import bisection

  proto = scoring.Protocol(phases=(1.1,), forward=(2.0, 30.0), backward=(1.0, 14.0), settle_s=3.0, after_s=1.5)
  with gait.on_host():
    plist = [gait.default_params(), gait.default_params(omega0=30.0)]
  alone = bisection.evaluate_gaits(plist, proto, chunk=16, name="biped.xml")
  grouped = bisection.evaluate_gaits(plist, proto, chunk=16, name="biped.xml", groups=[0, 0])
  assert np.isfinite(alone["forward"][0, 0]) and not alone["steady"][1]
  assert np.isnan(grouped["forward"][0, 0]) and grouped["cost"]["pushes"] < alone["cost"]["pushes"]
