"""The Python API checks its arguments as the command line does: hypothesis drives every API
function with arbitrary values in each argument; each call returns or raises one of the
project's own errors, never an exception from jax, numpy, mujoco or Python's internals. The runs
themselves are stood in for by stubs that assert the checked contract (no physics runs here)."""

import math
import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import mjxwalk
from mjxwalk import api
from mjxwalk.base import checks, spec
from mjxwalk.engine import sweep
from mjxwalk.results import budget

JUNK = st.one_of(
  st.none(),
  st.booleans(),
  st.integers(-(10**12), 10**12),
  st.floats(allow_nan=True, allow_infinity=True),
  st.text(max_size=6),
  st.lists(st.integers(-3, 3), max_size=3),
  st.dictionaries(st.sampled_from(["grid", "protocol", "name", "params", "x"]), st.integers(-3, 3), max_size=3),
)
OURS = (checks.ArgumentError, spec.SpecError, budget.ResourceError, sweep.SweepError)


def _ours(call):
  try:
    call()
  except OURS as e:
    assert type(e).__module__.startswith("mjxwalk") and str(e)
  except Exception as e:  # noqa: BLE001 - the test's point: name whatever escaped
    pytest.fail(f"{type(e).__module__}.{type(e).__name__} escaped the API's checks: {e}")


@pytest.fixture
def stubs(monkeypatch):
  """sweep.run, study.run and walk.walk replaced by checks of the contract the API promises them."""

  def fake_sweep(sp, out, resume=False, weights=None, progress=True, traces=None, model="", force=False):
    assert isinstance(sp, spec.SweepSpec) and isinstance(out, str) and out
    assert all(isinstance(x, bool) for x in (resume, progress, force))
    assert weights is None or isinstance(weights, str)
    return {"status": "done"}

  def fake_study(sp, out, resume=False, weights=None, progress=True, model="", force=False):
    fake_sweep(sp, out, resume, weights, progress, None, model, force)
    return {"status": "done"}

  def fake_walk(seconds, model=None, **options):
    assert isinstance(seconds, float) and 0 < seconds <= api.MAX_WALK_S
    assert model in spec.MODELS.values() or os.path.isfile(model)
    for k, v in options.items():
      assert v is None or isinstance(v, (str, int, float, mjxwalk.core.rollout.Push)), (k, v)
      if isinstance(v, float):
        assert math.isfinite(v)
    return "walked"

  monkeypatch.setattr(sweep, "run", fake_sweep)
  monkeypatch.setattr(mjxwalk.engine.study, "run", fake_study)
  monkeypatch.setattr(mjxwalk.engine.study, "read_rows", lambda path: [])
  monkeypatch.setattr(api, "load_results", lambda out: "results")
  monkeypatch.setattr(mjxwalk.robot.walk, "walk", fake_walk)


TINY = "sweeps/tiny.toml"
SWEEP_ARGS = dict(
  preset=None, protocol=None, resume=False, weights=None, progress=False, traces=None, model="", force=False
)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(arg=st.sampled_from(["config", "out", *SWEEP_ARGS]), value=JUNK)
def test_run_sweep_and_run_study_with_any_value(stubs, tmp_path, arg, value):
  kw = dict(SWEEP_ARGS, config=TINY, out=str(tmp_path / "o"))
  kw[arg] = value
  config, out = kw.pop("config"), kw.pop("out")
  _ours(lambda: api.run_sweep(config, out, **kw))
  kw.pop("traces"), kw.pop("model")
  _ours(lambda: api.run_study(config, out, **kw))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
  arg=st.sampled_from(["seconds", "model", "K0", "alpha", "reset", "ground", "trace_every", "vx", "nope", "push"]),
  value=JUNK,
)
def test_run_walk_with_any_value(stubs, arg, value):
  kw = dict(seconds=1.0, model="fitted")
  kw[arg] = value
  _ours(lambda: api.run_walk(**kw))


@settings(max_examples=60, deadline=None)
@given(value=JUNK)
def test_load_results_with_any_value(value):
  _ours(lambda: api.load_results(value))


def test_the_checks_name_the_argument():
  with pytest.raises(checks.ArgumentError, match=r"seconds must be a finite number > 0, got nan"):
    api.run_walk(seconds=float("nan"))
  with pytest.raises(checks.ArgumentError, match=r"run_walk has no option 'k0'; allowed: generator, ground"):
    api.run_walk(seconds=1.0, k0=0.5)
  with pytest.raises(spec.SpecError, match=r"preset .quick. is not allowed; allowed: "):
    api.run_sweep(TINY, "x", preset="quick")
  with pytest.raises(checks.ArgumentError, match=r"resume must be True or False, got 'yes'"):
    api.run_sweep(TINY, "x", resume="yes")
