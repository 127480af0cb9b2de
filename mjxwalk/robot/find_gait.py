"""Does a robot walk, and if not, why: its card's gait with and without reset, and a short scan of
omega0 and alpha around the card's values when either falls (`mjxwalk gait`, docs/robots.md).

A walk is judged from its heel strikes: it falls (at which step, when, and how: the rollout's fall
cause), it stops stepping (no heel strike for rollout.NO_STRIKE_LIMIT: "no_strike"), or it walks,
steadily when the last strikes' step periods vary by at most STEADY_CV (their coefficient of
variation). A sole striking twice in a row is not counted as a step (rollout.counted_strike), so a
stumbling walk shows as long, uneven steps.
"""

import itertools

import numpy as np

from mjxwalk.core import biped
from mjxwalk.robot import gait, walk

STEADY_CV = 0.15  # a walk whose last step periods vary more than this (std / mean) is irregular
LAST_STEPS = 10  # the step periods judged
OMEGA0_SCALES = (0.8, 0.9, 1.1, 1.25)  # the scan: the card's omega0 times these
ALPHAS = (0.0, 0.4, 0.8)  # and these reset offsets, rad


def judge(r: walk.WalkResult, seconds: float) -> dict:
  """One walk's outcome: "walks" (steady or irregular) or "falls", with its numbers and why."""
  t = np.asarray(r.strike_t, float)
  t = t[np.isfinite(t)]
  periods = np.diff(t)[-LAST_STEPS:]
  cv = float(np.std(periods) / np.mean(periods)) if periods.size >= 3 else float("nan")
  out = dict(
    steps=int(r.steps), seconds=seconds, period_s=float(r.period_s), speed_mps=float(r.speed_mps), period_cv=cv
  )
  if r.fell:
    why = "stopped stepping" if r.fall_cause == biped.FALL_CAUSES[biped.FALL_NO_STRIKE] else r.fall_cause
    return dict(out, outcome="falls", fall_time_s=float(r.fall_time), fall_cause=r.fall_cause,
                why=f"falls at step {int(r.steps)}, {float(r.fall_time):.2f} s ({why})")  # fmt: skip
  steady = bool(np.isfinite(cv) and cv <= STEADY_CV)
  why = "walks steadily" if steady else f"walks, irregularly (step periods vary by {cv:.0%})"
  return dict(out, outcome="walks", steady=steady, why=why)


def walks(o: dict) -> bool:
  return o["outcome"] == "walks" and o.get("steady", False)


def find(model: str, seconds: float = 15.0, scan: bool = False, on_walk=None) -> dict:
  """The robot's gait (its MJCF's controller values: a card's CPG values) with and without reset;
  when either does not walk steadily (or scan), the same over omega0 x OMEGA0_SCALES and ALPHAS.
  on_walk(settings, condition, outcome) after each walk. Returns {default, scan (rows), found (the
  first settings that walk in both conditions, or None), verdict (a sentence)}."""

  def both(settings):
    row = dict(settings)
    for cond, reset in (("reset", 1.0), ("no_reset", 0.0)):
      r = walk.walk(seconds, model=model, reset=reset, trace_every=100, **settings)
      row[cond] = judge(r, seconds)
      if on_walk:
        on_walk(settings, cond, row[cond])
    return row

  p = gait.model_params(biped.load_model(model), model, generator="pattern")
  base = {k: float(str(np.float32(getattr(p.cpg, k)))) for k in ("omega0", "alpha")}
  default = both(base)
  rows, found = [], None
  if walks(default["reset"]) and walks(default["no_reset"]):
    found = base
  if scan or found is None:
    for s, a in itertools.product(OMEGA0_SCALES, ALPHAS):
      row = both(dict(omega0=round(base["omega0"] * s, 4), alpha=a))
      rows.append(row)
      if found is None and walks(row["reset"]) and walks(row["no_reset"]):
        found = {k: row[k] for k in ("omega0", "alpha")}
  if found == base:
    verdict = "the card's gait walks steadily with and without reset"
  elif found is not None:
    verdict = (
      f"the card's gait does not (with reset: {default['reset']['why']}; without: {default['no_reset']['why']}); "
      f"omega0 = {found['omega0']:g}, alpha = {found['alpha']:g} walks steadily with and without reset"
    )
  else:
    verdict = (
      f"no steady gait: with reset it {default['reset']['why']}, without it {default['no_reset']['why']}; "
      f"none of the {len(rows)} omega0 x alpha settings walked steadily in both conditions"
    )
  return dict(default=default, scan=rows, found=found, verdict=verdict, steady_cv=STEADY_CV, last_steps=LAST_STEPS)
