"""The case table: every (gait, phase, duration, direction, force) of a sweep, in a fixed order,
and the order in which pending cases enter the stream."""

import numpy as np


def case_table(sp):
  """All cases in a fixed order (gait, phase, duration, direction, force): dict of (N,) arrays."""
  rows = dict(gait=[], phase=[], duration=[], direction=[], force=[])
  for g in range(len(sp.gaits())):
    for pi in range(len(sp.phases)):
      for dur in sp.durations:
        for di, dname in enumerate(sp.directions):
          sign = 1.0 if dname == "forward" else -1.0
          for f in sp.forces[dname]:
            rows["gait"].append(g)
            rows["phase"].append(pi)
            rows["duration"].append(dur)
            rows["direction"].append(di)
            rows["force"].append(sign * f)
  return dict(
    gait=np.array(rows["gait"], np.int32),
    phase=np.array(rows["phase"], np.int32),
    duration=np.array(rows["duration"], np.float32),
    direction=np.array(rows["direction"], np.int32),
    force=np.array(rows["force"], np.float32),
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
