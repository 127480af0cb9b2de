"""Shared fixtures: the model, the default controller and one MJX walk, built once per session."""

import os

# Two XLA host devices, as `mjxwalk` itself gives a 2-core machine (cli.use_all_cpu_cores), so the
# tests' sweeps run the programs the commands run: one compile serves both (the shared cache).
if "xla_force_host_platform_device_count" not in os.environ.get("XLA_FLAGS", ""):
  os.environ["XLA_FLAGS"] = (os.environ.get("XLA_FLAGS", "") + " --xla_force_host_platform_device_count=2").strip()

import jax  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from mjxwalk import cli  # noqa: E402
from mjxwalk.core import biped, rollout  # noqa: E402
from mjxwalk.robot import walk  # noqa: E402


@pytest.fixture(scope="session", autouse=True)
def own_cache(tmp_path_factory):
  """The run's commands and subprocesses keep their XLA cache and traced programs in one fresh
  folder: a run neither reads the user's cache nor depends on what an earlier run left there. Under
  xdist the run's workers share it (the parent of their temporary folders is the run's), so that a
  program one worker compiled, another loads."""
  old = os.environ.get("MJXWALK_CACHE")
  if os.environ.get("PYTEST_XDIST_WORKER"):
    where = tmp_path_factory.getbasetemp().parent / "mjxwalk_cache"
    where.mkdir(exist_ok=True)
  else:
    where = tmp_path_factory.mktemp("mjxwalk_cache")
  os.environ["MJXWALK_CACHE"] = str(where)
  cli.use_compilation_cache()  # in this process too, as every command does: a program compiles once a run
  yield
  if old is None:
    os.environ.pop("MJXWALK_CACHE", None)
  else:
    os.environ["MJXWALK_CACHE"] = old


# The engine's tests (MJX against MuJoCo C, the numpy baseline, the 1 kHz loop) run on the nominal
# robot with the controller's own defaults, whose gait their windows are sized for; the default
# robot's walk has a test of its own (test_rollout).
NOMINAL = "biped.xml"


@pytest.fixture(scope="session")
def model():
  return biped.load_model(NOMINAL)


@pytest.fixture(scope="session")
def ix(model):
  return biped.Index.of(model)


@pytest.fixture(scope="session")
def params():
  return walk.default_params()


@pytest.fixture(scope="session")
def start(model, params):
  """(ControllerState, qpos, qvel, mjx.Model, mjx.Data) of the default start."""
  cs, qpos, qvel = walk.start(model, params)
  mx, dx = rollout.put(model, qpos, qvel)
  return cs, qpos, qvel, mx, dx


@pytest.fixture(scope="session")
def walk_with_reset():
  """A 16 s MJX walk of the learned DMPs with phase reset on the nominal robot (the acceptance walk)."""
  return walk.walk(16.0, model=NOMINAL)


@pytest.fixture(scope="session")
def short_trace(model, ix, params, start):
  """0.6 s of walking in MJX with a trace of every step (qpos, torques)."""
  cs, qpos, qvel, mx, dx = start
  sm, _, _, tr = rollout.rollout(mx, ix, params, cs, dx, rollout.no_push(), n_steps=600, trace_every=1)
  return jax.device_get(sm), {k: np.asarray(v) for k, v in jax.device_get(tr).items()}
