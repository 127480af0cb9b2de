"""mjxwalk: rhythmic DMPs as a CPG with phase resetting for a planar biped, in MuJoCo MJX.

The pure core (re-exported here) is jittable and does no I/O: `dmp`, `cpg`, `controller`,
`rollout`. The shells (`walk`, `demo`, `sweep`, `analysis`, `plots`, `cli`, `hardware`) call it.
"""

__version__ = "0.1.0"

import contextlib as _contextlib
import io as _io

with _contextlib.redirect_stdout(_io.StringIO()):  # mujoco.mjx prints "Failed to import warp" without warp
  from mujoco import mjx as _mjx  # noqa: F401

from mjxwalk.controller import ControllerParams, ControllerState, Sensors, controller_step  # noqa: F401
from mjxwalk.cpg import CPGParams, CPGState, cpg_step  # noqa: F401
from mjxwalk.dmp import DMPParams, DMPState, dmp_step  # noqa: F401
from mjxwalk.rollout import Push, Summary  # noqa: F401  (the function is mjxwalk.rollout.rollout)
