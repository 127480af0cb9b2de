"""The demonstration gait and learning the DMPs from it (a shell: files in, files out).

The demonstration is the biped walking under the analytic phase pattern (`generator="pattern"`),
recorded in MJX; one stride (left heel strike to left heel strike), averaged over the steady
strides, is the demonstrated trajectory. Its joint angles (time + one column per joint, CSV) and the DMP
weights learned from it ship in `mjxwalk/data/`; `mjxwalk demo` remakes both (`walk.record_demo`
records), `mjxwalk learn CSV` learns from a user's own demonstration.
"""

import functools
import importlib.resources
import json
import math
import os

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.base import files
from mjxwalk.core import biped, cpg, dmp

DEMO_CSV = "demo_gait.csv"
WEIGHTS_JSON = "dmp_weights.json"


def data_path(name: str) -> str:
  """Path of a shipped data file."""
  return str(importlib.resources.files("mjxwalk") / "data" / name)


class DemoError(ValueError):
  """A demonstration file or array that cannot be learned from."""


def validate_demo(t, q, source: str = "demo", joints=biped.JOINTS):
  """Checks a demonstration: t (T,) strictly increasing, evenly spaced; q (T, J) finite, one
  column per joint (joints: the robot's, leg by leg)."""
  t = np.asarray(t, float)
  q = np.asarray(q, float)
  if q.ndim != 2 or q.shape[1] != len(joints):
    got = q.shape[1] if q.ndim == 2 else q.ndim
    raise DemoError(f"{source}: expected {len(joints)} joint columns {tuple(joints)} after time, got {got}")
  if t.shape[0] != q.shape[0] or t.shape[0] < 20:
    raise DemoError(f"{source}: need at least 20 rows of time + {len(joints)} joint angles, got {t.shape[0]}")
  bad = np.argwhere(~np.isfinite(np.column_stack([t, q])))
  if bad.size:
    r, c = bad[0]
    raise DemoError(f"{source}: row {r + 1}, column {c + 1} is not a finite number")
  dt = np.diff(t)
  if np.any(dt <= 0):
    raise DemoError(f"{source}: time must increase strictly; row {int(np.argmax(dt <= 0)) + 2} does not")
  if np.max(np.abs(dt - np.median(dt))) > 0.01 * np.median(dt) + 1e-9:
    raise DemoError(
      f"{source}: samples must be evenly spaced in time (spacing varies from {dt.min():.6g} to {dt.max():.6g} s)"
    )
  return t, q


def read_csv(path: str, joints=biped.JOINTS):
  """(t, q) from a CSV of time + one angle per joint (joints: the robot's, leg by leg; a header
  line, '#' comments allowed)."""
  rows = []
  with open(path) as f:
    for k, line in enumerate(f, 1):
      line = line.strip()
      if not line or line.startswith("#"):
        continue
      cells = line.split(",")
      try:
        rows.append([float(x) for x in cells])
      except ValueError:
        if not rows:  # header
          continue
        raise DemoError(f"{path}: line {k} is not numeric: {line[:60]!r}") from None
      if len(cells) != 1 + len(joints):
        raise DemoError(
          f"{path}: line {k} has {len(cells)} columns; expected {1 + len(joints)} (time, {', '.join(joints)})"
        )
  if not rows:
    raise DemoError(f"{path}: no data rows")
  a = np.array(rows)
  return validate_demo(a[:, 0], a[:, 1:], path, joints)


def write_csv(path: str, t, q, comment: str = "", joints=biped.JOINTS):
  """Writes a demonstration CSV (atomically): time, then one column per joint."""
  header = "time_s," + ",".join(f"{j}_rad" for j in joints)
  lines = [f"# {line}" for line in comment.splitlines()] + [header]
  lines += [f"{ti:.6f}," + ",".join(f"{v:.6f}" for v in qi) for ti, qi in zip(t, q)]
  files.write_text(path, "\n".join(lines) + "\n")


def learn(
  t,
  q,
  dt: float = 0.001,
  period=None,
  phase0: float = 0.0,
  n_kernels: int = 25,
  method: str = "batch",
  legs=cpg.BIPED,
) -> dmp.DMPParams:
  """Learns DMPs from a demonstration: rows from a left heel strike over whole periods, one
  column per joint of the layout legs (joints per leg).

  period: s (default: the span of t plus one sample, i.e. t holds exactly one period); phase0:
  the CPG phase the first row stands for (default 0: the first row is a left heel strike, the
  phase frame's 0, so that alpha = 0 resets to the demonstration's own strike, Eq. 11).
  Resamples one period at dt, averaging over periods.
  """
  t, q = validate_demo(t, q, joints=[f"joint {j}" for j in range(sum(legs))])
  step = float(np.median(np.diff(t)))
  span = t[-1] - t[0] + step
  if period is None:
    period = span
  if not (period > 0 and math.isfinite(period)) or period > span + 1e-9:
    raise DemoError(f"period must be > 0 and at most the demo's span {span:.4g} s, got {period}")
  n = int(round(period / dt))
  periods = max(1, int(span / period + 1e-6))
  grid = (np.arange(n) + 0.5) * (period / n)
  rel = t - t[0]
  y = np.mean(
    [
      np.stack([np.interp(grid + k * period, rel, q[:, j], period=None) for j in range(q.shape[1])], 1)
      for k in range(periods)
    ],
    axis=0,
  )
  omega = 2 * np.pi / (n * dt)
  joint_phase0 = phase0 + 0.5 * omega * dt + cpg.limb_offset(legs)  # each joint's own oscillator
  return dmp.fit(y, omega, dt, n_kernels=n_kernels, phase0=joint_phase0, method=method)


@functools.lru_cache(maxsize=8)
def _learn_cached(path: str, mtime: float, joints: tuple, legs: tuple) -> dmp.DMPParams:
  t, q = read_csv(path, joints)
  return learn(t, q, legs=legs)


def learn_file(path: str, joints=biped.JOINTS, legs=cpg.BIPED) -> dmp.DMPParams:
  """The DMPs learned (learn's defaults) from a demonstration CSV (read_csv's format) of a robot's
  joints (leg by leg, legs: joints per leg), once per version of the file."""
  return _learn_cached(path, os.path.getmtime(path), tuple(joints), tuple(legs))


def save_weights(path: str, p: dmp.DMPParams, meta: dict, joints=biped.JOINTS):
  """Writes DMP parameters as JSON (atomically)."""
  doc = dict(
    meta=meta,
    joints=list(joints),
    w=np.asarray(p.w).tolist(),
    c=np.asarray(p.c).tolist(),
    h=np.asarray(p.h).tolist(),
    y_m=np.asarray(p.y_m).tolist(),
    alpha_z=float(p.alpha_z),
    beta_z=float(p.beta_z),
  )
  files.write_json(path, doc)


def load_weights(path=None) -> dmp.DMPParams:
  """DMP parameters from JSON (default: the shipped weights learned from the shipped demo)."""
  with open(path or data_path(WEIGHTS_JSON)) as f:
    doc = json.load(f)
  a = lambda k: jnp.asarray(doc[k], float)
  w = a("w")
  n = len(doc.get("joints", biped.JOINTS))
  if w.ndim != 3 or w.shape[0] != n or w.shape[2] != 2:
    raise DemoError(f"{path}: 'w' must have shape ({n}, N, 2) for its {n} joints, got {tuple(w.shape)}")
  return dmp.DMPParams(w=w, c=a("c"), h=a("h"), y_m=a("y_m"), alpha_z=a("alpha_z"), beta_z=a("beta_z"))


def reproduction_error(p: dmp.DMPParams, t, q, period=None, phase0: float = 0.0, dt: float = 0.001, legs=cpg.BIPED):
  """RMS error (J,) rad of the primitives run open loop (on their limit cycle) against the demo.

  The demo is taken as `learn` takes it (rows from phi_ref = phase0, one period averaged).
  """
  t, q = validate_demo(t, q, joints=[f"joint {j}" for j in range(sum(legs))])
  step = float(np.median(np.diff(t)))
  period = period or (t[-1] - t[0] + step)
  n = int(round(period / dt))
  omega = 2 * np.pi / (n * dt)
  phi0 = jnp.asarray(phase0, float) + jnp.asarray(cpg.limb_offset(legs))
  r = jnp.ones(sum(legs))
  s = dmp.init_state(p, phi0, r, omega, dt)

  def body(s, k):
    s2, _ = dmp.dmp_step(p, s, phi0 + k * omega * dt, r, omega, dt)
    return s2, s.y

  _, ys = jax.lax.scan(body, s, jnp.arange(n))
  ref = np.stack([np.interp(np.arange(n) * dt, t - t[0], q[:, j]) for j in range(q.shape[1])], 1)
  return np.sqrt(np.mean((np.asarray(ys) - ref) ** 2, axis=0))
