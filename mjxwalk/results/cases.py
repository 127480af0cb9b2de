"""The case table: every (gait, phase, duration, direction, force) of a sweep, in a fixed order,
and the order in which pending cases enter the stream."""

import numpy as np


def case_count(sp) -> int:
  """How many cases case_table(sp) holds, counted without building it."""
  per_phase = len(sp.durations) * sum(len(sp.forces[d]) for d in sp.directions)
  return sp.gait_count() * len(sp.phases) * per_phase


def case_table(sp):
  """All cases in a fixed order (gait, phase, duration, direction, force): dict of (N,) arrays,
  built as arrays (about 20 bytes a case)."""
  dirs = [
    (di, 1.0 if d == "forward" else -1.0, np.asarray(sp.forces[d], np.float64)) for di, d in enumerate(sp.directions)
  ]
  inner_dir = np.concatenate([np.full(f.size, di, np.int32) for di, _, f in dirs])  # one duration's pushes
  inner_force = np.concatenate([sign * f for _, sign, f in dirs]).astype(np.float32)
  n_in, n_d, n_p, n_g = inner_dir.size, len(sp.durations), len(sp.phases), len(sp.gaits())
  outer = n_g * n_p * n_d  # (gait, phase, duration) blocks in order, each with the inner pushes
  block = np.arange(outer)
  return dict(
    gait=np.repeat((block // (n_p * n_d)).astype(np.int32), n_in),
    phase=np.repeat((block // n_d % n_p).astype(np.int32), n_in),
    duration=np.repeat(np.asarray(sp.durations, np.float32)[block % n_d], n_in),
    direction=np.tile(inner_dir, outer),
    force=np.tile(inner_force, outer),
  )


def queue_order(cases, pending):
  """The order in which pending cases (indices into case_table) enter the stream: the hardest
  push first (largest |force| x duration), the table's order among equals.

  Hard pushes make the long cases (a gait that takes many strikes to settle near its tolerance)
  and the quick falls above it; starting them first leaves the quick small pushes for the end,
  so the stream's last windows run fewer cases in a half-empty batch (longest-first scheduling).
  Outcomes do not depend on the order (a case's arithmetic is its own)."""
  pending = np.asarray(pending, np.int64)
  impulse = np.abs(cases["force"][pending].astype(np.float64) * cases["duration"][pending])
  return [int(c) for c in pending[np.argsort(-impulse, kind="stable")]]
