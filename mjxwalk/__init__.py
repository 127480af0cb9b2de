"""mjxwalk: rhythmic DMPs as a CPG with phase resetting for a planar biped, in MuJoCo MJX.

The pure core (re-exported here) is jittable and does no I/O: `dmp`, `cpg`, `controller`,
`rollout`. The engines (`walk`, `sweep`, `study`, `ground_sweep`) and shells (`plots`, `cli`,
`hardware`) call it. For notebooks: `run_sweep`, `load_results`, `run_study` and `run_walk`
(mjxwalk.api), loaded on first use.
"""

import contextlib as _contextlib
import io as _io

from mjxwalk.base.constants import VERSION as __version__  # noqa: F401
from mjxwalk.base.xla_guard import apply_or_warn as _guard

_guard()  # before any JAX backend starts: a known CPU miscompile off (mjxwalk.base.xla_guard)

with _contextlib.redirect_stdout(_io.StringIO()):  # mujoco.mjx prints "Failed to import warp" without warp
  from mujoco import mjx as _mjx  # noqa: F401

from mjxwalk.core.controller import ControllerParams, ControllerState, Sensors, controller_step  # noqa: F401, E402
from mjxwalk.core.cpg import CPGParams, CPGState, cpg_step  # noqa: F401, E402
from mjxwalk.core.dmp import DMPParams, DMPState, dmp_step  # noqa: F401, E402
from mjxwalk.core.rollout import Push, Summary  # noqa: F401, E402  (the function is mjxwalk.core.rollout.rollout)

_API = ("run_sweep", "load_results", "run_study", "run_walk", "Results")


_LAYERS = ("base", "core", "robot", "results", "engine", "search", "cycle", "perf")


def __getattr__(name):  # PEP 562: the API's engines are imported when first asked for
  if name in _API:
    from mjxwalk import api

    return getattr(api, name)
  import importlib
  import importlib.util

  for layer in _LAYERS:  # a module by its name before the house moved into folders (`from mjxwalk import sweep`)
    if importlib.util.find_spec(f"mjxwalk.{layer}.{name}") is not None:
      return importlib.import_module(f"mjxwalk.{layer}.{name}")
  raise AttributeError(f"module 'mjxwalk' has no attribute {name!r}")
