"""A finished sweep's summaries: summary.json (the headline in both readings of "tolerated", and,
with numerical replicates, an interval on every mean and ratio), summary.md and tolerance.csv.

With R replicates (engine.replicates) each case near a boundary has R outcomes. Each replicate's
status column gives its own tolerance curves and headline; a mean's interval is the 95 %
prediction interval for one more replicate (mean +- t(0.975, R-1) sd sqrt(1 + 1/R) over the R
headlines), widened to hold every replicate's value: how far another processor's rounding may
move the number. A ratio's interval is its two means' intervals divided (interval arithmetic: the
two conditions' roundings are independent). One replicate: no interval (`null`)."""

import math
import os

import numpy as np

from mjxwalk.base import files
from mjxwalk.results import analysis

METHOD = "95 % prediction interval for one more replicate (t on R-1 df), widened to hold every replicate"
_T975 = (12.71, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.16, 2.145, 2.131)
READINGS = ("mean_tolerated_N", "max_tolerated_mean_N")


def interval(values):
  """[lo, hi] of METHOD over the replicates' values (None where fewer than 2, or any is None)."""
  if len(values) < 2 or any(v is None for v in values):
    return None
  x = np.asarray(values, float)
  t = _T975[len(x) - 2] if len(x) - 2 < len(_T975) else 1.96
  half = t * x.std(ddof=1) * math.sqrt(1 + 1 / len(x))
  return [float(min(x.mean() - half, x.min())), float(max(x.mean() + half, x.max()))]


def _ratio(hl, direction, reading):
  a, b = hl.get("reset", {}).get(direction), hl.get("no_reset", {}).get(direction)
  if not a or not b or not a.get(reading) or not b.get(reading):
    return None
  return a[reading] / b[reading]


def replicate_spread(sp, table, statuses) -> tuple:
  """(the per-phase tolerance rows of replicate 0 with each curve's range over the replicates,
  {cond: {direction: {reading_interval, reading_replicates}}}, {direction: ratios and intervals})."""
  per = [analysis.tolerance_table(sp, dict(table, status=st)) for st in statuses]
  heads = [analysis.headline(analysis.summarize(sp, rows), sp.conditions, sp.durations) for rows in per]
  rows = per[0]
  for i, r in enumerate(rows):
    vals = [p[i]["monotone_N"] for p in per]
    r["monotone_lo_N"], r["monotone_hi_N"] = float(np.min(vals)), float(np.max(vals))
  means = {}
  for cond in sp.conditions:
    for d in heads[0].get(cond, {}):
      for reading in READINGS:
        vals = [h.get(cond, {}).get(d, {}).get(reading) for h in heads]
        means.setdefault(cond, {}).setdefault(d, {})[f"{reading}_replicates"] = vals
        means[cond][d][f"{reading}_interval"] = interval(vals)
  ratios = {}
  for d in sp.directions:
    for reading, name in zip(READINGS, ("first_fall", "largest")):
      ratios.setdefault(d, {})[name] = _ratio(heads[0], d, reading)
      num = means.get("reset", {}).get(d, {}).get(f"{reading}_interval")
      den = means.get("no_reset", {}).get(d, {}).get(f"{reading}_interval")
      ratios[d][f"{name}_interval"] = ratio_interval(num, den)
  return rows, means, ratios


def ratio_interval(num, den):
  """The ratio's interval from its two means' intervals (interval arithmetic): rounding moves the
  two conditions' means independently, so a replicate's own ratio is not one draw of it. None
  where either is missing or the denominator's interval holds 0."""
  if not num or not den or den[0] * den[1] <= 0:
    return None
  q = [a / b for a in num for b in den]
  return [min(q), max(q)]


def write_summary(out_dir, sp, table, manifest, statuses=None):
  """Writes summary.json, summary.md and tolerance.csv into the results folder. statuses: the
  status column of each replicate (engine.replicates.statuses), the first pass's first."""
  statuses = [table["status"]] if statuses is None else statuses
  rows, means, ratios = replicate_spread(sp, table, statuses)
  groups = analysis.summarize(sp, rows)
  doc = dict(
    name=sp.name,
    cases=manifest["cases"],
    cases_run=manifest.get("cases_run"),
    wall_s=manifest["timings"]["total_s"],
    device=manifest["device"],
    paper=analysis.PAPER,
    groups=groups,
  )
  doc.update(analysis.headline(groups, sp.conditions, sp.durations))
  for cond, by_dir in means.items():
    for d, extra in by_dir.items():
      doc[cond][d].update(extra)
  doc["ratios"] = ratios
  rep = manifest.get("replicates") or {}
  doc["replicates"] = dict(rep, replicates=len(statuses), method=METHOD if len(statuses) > 1 else None)
  files.write_json(os.path.join(out_dir, "summary.json"), doc)
  files.write_text(os.path.join(out_dir, "summary.md"), analysis.summary_markdown(doc))
  head = "condition,params,duration_s,direction,phase_rad,state,monotone_N,max_tolerated_N,monotone_lo_N,monotone_hi_N"
  lines = [head]
  for r in rows:
    params = ";".join(f"{k}={v:g}" for k, v in sorted(r["params"].items()))
    lines.append(
      f"{r['condition']},{params},{r['duration_s']:.4f},{r['direction']},{r['phase_rad']:.4f},"
      f"{r['state']},{r['monotone_N']:.4f},{r['max_tolerated_N']:.4f},{r['monotone_lo_N']:.4f},{r['monotone_hi_N']:.4f}"
    )
  files.write_text(os.path.join(out_dir, "tolerance.csv"), "\n".join(lines) + "\n")
  return doc
