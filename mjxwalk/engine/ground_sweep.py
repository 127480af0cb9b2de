"""The ground sweep: survival of unpushed walks over randomised grounds (floor friction x slope),
every sample a batched mjx.Model field (ground.randomised), all vmapped in one compiled program."""

import functools

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.base import files
from mjxwalk.base.constants import strike_capacity
from mjxwalk.core import biped, rollout
from mjxwalk.robot import gait, ground


@functools.partial(jax.jit, static_argnames=("ix", "n_steps", "max_strikes"))
def _walk_batch(mx_b, ix, gp, cs0, d0, n_steps: int, max_strikes: int):
  axes = ground.batch_axes(mx_b)
  run = lambda m, p, cs, d: rollout.rollout(
    m, ix, p, cs, d, rollout.no_push(), n_steps=n_steps, max_strikes=max_strikes
  )[0]
  return jax.vmap(run, in_axes=(axes, 0, 0, 0))(mx_b, gp, cs0, d0)


def survival(
  friction,
  slope_deg,
  seconds: float = 20.0,
  conditions=("reset", "no_reset"),
  weights=None,
  chunk: int = 64,
  model: str = biped.DEFAULT_MODEL,
) -> dict:
  """Walks the flat-floor biped from the default start for `seconds` on each (friction, slope)
  sample under each condition, all vmapped in one program (model fields batched).

  Runs `chunk` walks at a time (XLA on the CPU is fastest at small batches). Returns dict of
  (C, B) arrays: fell, steps, fall_time (s, inf if none), fall_cause; and the
  conditions. friction: (B,) floor sliding coefficients; slope_deg: (B,) uphill > 0.
  """
  friction = np.asarray(friction, np.float32)
  slope_deg = np.asarray(slope_deg, np.float32)
  if friction.shape != slope_deg.shape or friction.ndim != 1:
    raise ground.GroundError(
      f"friction {friction.shape} and slope_deg {slope_deg.shape} must be equal-length 1-d arrays"
    )
  if not (np.all(friction > 0) and np.all(np.isfinite(friction))):
    raise ground.GroundError("friction values must be finite and > 0")
  if not np.all(np.abs(slope_deg) <= 15.0):
    raise ground.GroundError("slope_deg values must lie in -15 .. 15 degrees")
  m = biped.load_model(model)
  ix = biped.Index.of(m)
  n_b, n_c = friction.size, len(conditions)
  plist = [gait.model_params(m, model, "dmp", weights, reset=1.0 if c == "reset" else 0.0) for c in conditions]
  mx, cs_g, d_g = gait.gait_starts(m, plist)  # each condition's default start, stacked (C,)
  rep = lambda tree: jax.tree.map(lambda a: jnp.repeat(a, n_b, 0), tree)  # (C,) -> (C * B,), condition-major
  gp, cs0, d0 = rep(jax.tree.map(lambda *a: jnp.stack(a), *plist)), rep(cs_g), rep(d_g)
  n_steps = int(round(seconds / m.opt.timestep))
  max_strikes = strike_capacity(seconds)
  fr_all, sl_all = np.tile(friction, n_c), np.tile(slope_deg, n_c)
  parts = []
  for lo in range(0, n_b * n_c, chunk):  # one compiled program: every chunk padded to `chunk`
    idx = np.arange(lo, lo + chunk) % (n_b * n_c)
    pick = lambda tree: jax.tree.map(lambda a: a[idx], tree)
    mx_b = ground.randomised(mx, m, fr_all[idx], sl_all[idx])
    sm = _walk_batch(mx_b, ix, pick(gp), pick(cs0), pick(d0), n_steps, max_strikes)
    parts.append(jax.device_get(sm))
  sm = jax.tree.map(lambda *a: np.concatenate(a)[: n_b * n_c], *parts)
  shape = lambda a: np.asarray(a).reshape(n_c, n_b)
  return dict(
    conditions=tuple(conditions),
    friction=friction,
    slope_deg=slope_deg,
    fell=shape(sm.fell),
    steps=shape(sm.steps),
    fall_time=shape(sm.fall_time),
    fall_cause=shape(sm.fall_cause),
  )


def write_survival_csv(path: str, r: dict):
  """survival()'s result as CSV, one row per (condition, sample), written atomically."""
  lines = ["sample,friction,slope_deg,condition,survived,steps,fall_time_s,fall_cause"]
  fr, sl = r["friction"], r["slope_deg"]
  for ci, cond in enumerate(r["conditions"]):
    for k in range(fr.size):
      ft = r["fall_time"][ci, k]
      lines.append(
        f"{k},{fr[k]:.4f},{sl[k]:.4f},{cond},{not r['fell'][ci, k]},{r['steps'][ci, k]},"
        f"{'' if not np.isfinite(ft) else f'{ft:.3f}'},{biped.FALL_CAUSES[r['fall_cause'][ci, k]]}"
      )
  files.write_text(path, "\n".join(lines) + "\n")
