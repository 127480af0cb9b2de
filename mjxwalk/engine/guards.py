"""The resource guards the commands and the API run before a run allocates or compiles anything:
its size (budget.py) from the config and the robot's shapes, against the memory free now."""

import jax

from mjxwalk.base import host
from mjxwalk.core import biped
from mjxwalk.engine import programs
from mjxwalk.results import budget
from mjxwalk.robot import gait


def snapshot_bytes(sp) -> int:
  """The bytes of one gait's snapshot at one phase (controller state and mjx.Data) of sp's robot,
  from shapes alone (nothing allocated)."""
  m = biped.load_model(sp.model_file or biped.DEFAULT_MODEL)
  with gait.on_host():
    cs, d = gait.gait_shapes(m, [gait.default_params()])
    snaps = programs.snapshot_shapes(biped.Index.of(m), cs, d, 1)
  return int(sum(a.size * a.dtype.itemsize for a in jax.tree.leaves(snaps)))


def sweep(sp, what: str = None):
  """Raises budget.ResourceError when sweep sp cannot fit (budget.refusal), before anything is
  built: the case count from the config, the memory against host.free_memory."""
  slots = host.batch_slots(sp.chunk, 1, jax.local_devices()[0].platform)
  s = budget.sweep_size(sp, snapshot_bytes(sp), slots)
  host_free, device_free = host.free_memory()
  why = budget.refusal(s, host_free, device_free, what or f"sweep {sp.name!r}")
  if why:
    raise budget.ResourceError(why)


def run(
  what: str, cases: int, gaits: int, phases: int, slots: int, largest: tuple, model: str = "", force=False, batched=True
):
  """Raises budget.ResourceError when a search or limit-cycle run of this size cannot fit:
  `cases` rollouts from gaits x phases snapshots of the robot `model`, in batches of `slots`;
  batched: the slots run in batches of at most host.batch_slots (False: all at once, as one vmap);
  nothing with force."""
  if force:
    return
  sp = type("Robot", (), dict(model_file=model))  # what snapshot_bytes reads
  s = budget.size(cases, gaits, phases, largest, snapshot_bytes(sp), host.batch_slots(slots) if batched else slots)
  host_free, device_free = host.free_memory()
  why = budget.refusal(s, host_free, device_free, what)
  if why:
    raise budget.ResourceError(why)
