"""Parameter studies: gait metrics on known strike sequences, a grid point against the same point
run alone, and clear errors for bad study configs."""

import json
import os

import numpy as np
import pytest

from mjxwalk import cli
from mjxwalk.base import spec
from mjxwalk.engine import study, sweep
from mjxwalk.results import store
from mjxwalk.robot import walk

TINY_STUDY = """
name = "study_test"
[protocol]
settle_s = 4.0
steps_after = 3
horizon_s = 3.0
chunk = 8
[study]
walk_s = 6.0
[grid]
force_N = {forward = [4.0, 40.0], backward = [2.0]}
phase_rad = [1.5]
condition = ["reset"]
[params]
K0 = [0.0, 0.05]
"""


def test_gait_metrics_of_a_known_sequence():
  """Strides that settle at 0.84 s after six wobbling ones: steady, period 0.42, speed 1 m/s."""
  steps = np.r_[[0.5, 0.3, 0.5, 0.35, 0.48, 0.4], np.full(20, 0.42)]
  t = np.r_[0.0, np.cumsum(steps)]
  x = t * 1.0
  pad = lambda a: np.r_[a, np.full(10, np.nan)]
  got = study.gait_metrics(pad(t), pad(x), fell=False, omega_hat=6.0)
  assert got["steady"] and got["steps"] == t.size
  assert got["period_s"] == pytest.approx(0.42)
  assert got["speed_mps"] == pytest.approx(1.0)
  # stride k = t[k+2] - t[k]; the last off stride (> 2 % from 0.84) is k = 5 (0.4 + 0.42), so
  # strides are steady from k = 6, which ends at strike 8.
  assert got["steps_to_converge"] == 8
  # A period-2 limp (0.38 / 0.46 alternating) has constant strides: steady, not a failure.
  limp = np.r_[0.0, np.cumsum(np.tile([0.38, 0.46], 12))]
  assert study.gait_metrics(limp, limp * 0.9, False, 6.0)["steady"]
  # A fall, or too few strikes, is never steady.
  assert not study.gait_metrics(pad(t), pad(x), fell=True, omega_hat=6.0)["steady"]
  assert not study.gait_metrics(t[:8], x[:8], fell=False, omega_hat=6.0)["steady"]


@pytest.fixture(scope="module")
def tiny_study(tmp_path_factory):
  out = tmp_path_factory.mktemp("study")
  cfg = out / "study.toml"
  cfg.write_text(TINY_STUDY)
  sp = spec.load(str(cfg))
  doc = study.run(sp, str(out / "res"), progress=False)
  return sp, doc, study.read_rows(str(out / "res" / "study.csv")), out


@pytest.mark.slow
def test_grid_point_equals_the_point_alone(tiny_study, tmp_path):
  """K0 = 0.05 inside the K0 grid: the same walk metrics as walk.walk alone, and the same push
  outcomes as a sweep of that one point."""
  sp, doc, rows, out = tiny_study
  assert doc["status"] == "done" and len(rows) == 2
  row = [r for r in rows if r["K0"] == 0.05][0]
  alone = walk.walk(sp.study["walk_s"], trace_every=0, K0=0.05)
  got = study.gait_metrics(alone.strike_t, np.zeros_like(alone.strike_t), alone.fell, alone.omega_hat)
  assert row["steps"] == alone.steps
  # Batched and single float32 programs round differently; through contact events that moves heel
  # strikes by up to a tick (1 ms), i.e. omega_hat by a few 1e-3 rad/s (as in test_vmap_equals_loop).
  assert row["omega_hat"] == pytest.approx(alone.omega_hat, abs=5e-3)
  assert row["period_s"] == pytest.approx(got["period_s"], abs=2e-3)
  # the pushes: the same point as a one-gait sweep
  one = TINY_STUDY.replace("K0 = [0.0, 0.05]", "K0 = [0.05]")
  (tmp_path / "one.toml").write_text(one)
  sweep.run(spec.load(str(tmp_path / "one.toml")), str(tmp_path / "one"), progress=False)
  a = store.read_results_csv(str(out / "res" / "pushes" / "results.csv"))
  b = store.read_results_csv(str(tmp_path / "one" / "results.csv"))
  in_grid = np.array(["K0=0.05" in p for p in a["params"]])
  np.testing.assert_array_equal(a["status"][in_grid], b["status"])
  np.testing.assert_array_equal(a["steps_after"][in_grid], b["steps_after"])
  assert set(b["status"]) >= {"tolerated", "fell"}  # 4 N walks on, 40 N topples: the test can fail


def test_study_figures_and_findings_from_its_rows(tmp_path, capsys):
  """`mjxwalk figure study` draws a study folder's rows; findings name the paper's choice and the
  best points as the rows hold them (a study of K0 x anneal x alpha, tests/data/study.csv)."""
  data = os.path.join(os.path.dirname(__file__), "data", "study.csv")
  rows = study.read_rows(data)
  assert len(rows) == 24 and all(r["condition"] == "reset" for r in rows)
  found = study.findings(rows)["reset"]
  paper = [r for r in rows if (r["K0"], r["alpha"], r["anneal"]) == (0.05, 0.8, 1.0)][0]
  assert found["paper_choice"]["period_s"] == paper["period_s"]
  best = max((r for r in rows if r["steady"]), key=lambda r: abs(r["mean_forward_N"]))
  assert found["best_mean_forward_N"]["mean_forward_N"] == best["mean_forward_N"]
  assert found["steady_points"] == sum(r["steady"] for r in rows) < 24  # alpha = 0 does not walk
  (tmp_path / "study.csv").write_bytes(open(data, "rb").read())
  assert cli.main(["figure", "study", str(tmp_path)]) == 0
  assert os.path.getsize(tmp_path / "study_heatmaps.png") > 10_000
  assert os.path.getsize(tmp_path / "period_vs_alpha.png") > 10_000


@pytest.mark.slow
def test_study_writes_figures_and_json(tiny_study, capsys):
  _, doc, rows, out = tiny_study
  with open(out / "res" / "study.json") as f:
    saved = json.load(f)
  assert saved["gaits"] == 2 and saved["findings"]["reset"]["points"] == 2
  assert cli.main(["figure", "study", str(out / "res")]) == 0
  assert os.path.getsize(out / "res" / "study_heatmaps.png") > 10_000


@pytest.mark.parametrize(
  "edit, msg",
  [
    (lambda s: s.replace("walk_s = 6.0", "walk_s = -1.0"), "study.walk_s must be >= 2.0, got -1.0"),
    (lambda s: s.replace("walk_s = 6.0", "walk_s = 6.0\nsteps = 3"), "unknown key 'study.steps'"),
    (lambda s: s.replace("K0 = [0.0, 0.05]", "K0 = [0.0, 20.0]"), "params.K0 value 20.0 is out of range"),
    (lambda s: s.replace("K0 = [0.0, 0.05]", "gain = [1.0]"), "unknown key 'params.gain'"),
  ],
)
def test_bad_study_configs_are_named(tmp_path, capsys, edit, msg):
  cfg = tmp_path / "bad.toml"
  cfg.write_text(edit(TINY_STUDY))
  assert cli.main(["study", str(cfg), "--out", str(tmp_path / "o")]) == 2
  assert msg in capsys.readouterr().err
  assert not (tmp_path / "o").exists()  # nothing started


def test_study_needs_a_grid(tmp_path, capsys):
  cfg = tmp_path / "nogrid.toml"
  cfg.write_text(TINY_STUDY.split("[params]")[0])
  assert cli.main(["study", str(cfg), "--out", str(tmp_path / "o")]) == 2
  assert "a study needs a [params] grid" in capsys.readouterr().err
