"""The Python API: run_sweep and load_results give back what the sweep wrote; configs as files,
dicts or specs, with presets and protocol overrides; run_walk is walk.walk."""

import json
import os

import numpy as np
import pytest

import mjxwalk
from mjxwalk import api, cli
from mjxwalk.base import spec
from mjxwalk.engine import sweep
from mjxwalk.results import store
from mjxwalk.robot import walk

TINY = os.path.join(os.path.dirname(__file__), "..", "sweeps", "tiny.toml")


@pytest.mark.slow
def test_run_sweep_returns_what_it_wrote(tmp_path):
  # the traces the commands keep (the run's own cache): this sweep's programs serve the others'
  res = mjxwalk.run_sweep(TINY, out=tmp_path / "run", progress=False, traces=cli.runtime.trace_folder())
  table = store.read_results_csv(str(tmp_path / "run" / "results.csv"))
  assert set(res.cases) == set(table) and res.cases["status"].size == 32
  for k in table:
    np.testing.assert_array_equal(res.cases[k], table[k])
  with open(tmp_path / "run" / "summary.json") as f:
    assert res.summary == json.load(f)
  assert res.manifest["status"] == "done" and res.manifest["spec"]["name"] == "tiny"
  sp = spec.load(TINY)
  assert len(res.tolerance) == len(sp.conditions) * len(sp.directions) * len(sp.phases) == 16
  again = mjxwalk.load_results(tmp_path / "run")
  np.testing.assert_array_equal(again.cases["status"], res.cases["status"])
  pandas = pytest.importorskip("pandas")
  df = res.to_pandas()
  assert isinstance(df, pandas.DataFrame) and len(df) == 32 and list(df["status"]) == list(table["status"])


def test_configs_as_files_dicts_and_specs_with_presets():
  with open(TINY, "rb") as f:
    doc = spec.tomllib.load(f)
  assert api._spec(doc) == spec.load(TINY)
  fast = api._spec(doc, preset="fast", protocol=dict(chunk=8))
  assert fast == spec.load(TINY, dict(chunk=8), preset="fast")
  assert (fast.solver_iterations, fast.ls_iterations, fast.converge_strikes, fast.chunk) == (2, 4, 4, 8)
  assert fast.preset == "fast" and sweep.spec_hash(fast) != sweep.spec_hash(spec.load(TINY))
  sp = spec.load(TINY)
  assert api._spec(sp) is sp
  with pytest.raises(spec.SpecError, match="preset 'faster' is not allowed; allowed: fast"):
    api._spec(TINY, preset="faster")


def test_load_results_of_an_unfinished_folder_says_so(tmp_path):
  with pytest.raises(sweep.SweepError, match="holds no results.csv"):
    mjxwalk.load_results(tmp_path)


def test_run_walk_is_the_walk(monkeypatch):
  """run_walk hands its arguments to walk.walk and returns its WalkResult (the walk itself is
  tested against MuJoCo C in test_rollout and test_hardware)."""
  calls = []
  monkeypatch.setattr(walk, "walk", lambda *a, **k: calls.append((a, k)) or "the walk's result")
  assert mjxwalk.run_walk(3.0, reset=0.0, ground="slope", slope_deg=2.0) == "the walk's result"
  assert mjxwalk.run_walk(3.0, model="nominal") == "the walk's result"
  assert calls == [
    ((3.0,), dict(model="biped_fitted.xml", reset=0.0, ground="slope", slope_deg=2.0)),
    ((3.0,), dict(model="biped.xml")),
  ]


def test_run_study_needs_a_params_grid(tmp_path):
  with pytest.raises(spec.SpecError, match="a study needs a \\[params\\] grid"):
    mjxwalk.run_study(TINY, out=tmp_path / "study")
  assert not (tmp_path / "study").exists()  # nothing started


def test_an_unknown_model_is_named():
  with pytest.raises(spec.SpecError, match=r"model 'bogus' is not allowed; allowed: fitted, nominal"):
    mjxwalk.run_walk(1.0, model="bogus")
