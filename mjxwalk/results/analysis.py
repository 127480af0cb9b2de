"""Tolerance extraction and the sweep summary (paper Sec. IV, Fig. 3)."""

import csv
import os

import numpy as np

from mjxwalk.base import paper
from mjxwalk.base.status import NOT_RUN, Status

PAPER = paper.TOLERANCE


def tolerance(forces, tolerated):
  """(monotone, max_any) for one (phase, direction): magnitudes on a grid and their outcomes.

  monotone: the largest |force| such that it and every smaller grid force were tolerated (0 if
  the smallest failed, or NaN if nothing was run); max_any: the largest tolerated |force| at all
  (NaN if none). forces: (F,) magnitudes; tolerated: (F,) bool, or None entries for no case.
  """
  forces = np.asarray(forces, float)
  tol = np.asarray(tolerated, float)  # NaN = not run
  ran = ~np.isnan(tol)
  if not ran.any():
    return np.nan, np.nan
  order = np.argsort(forces[ran])
  f, t = forces[ran][order], tol[ran][order] > 0.5
  fails = np.flatnonzero(~t)
  monotone = f[-1] if fails.size == 0 else (f[fails[0] - 1] if fails[0] > 0 else 0.0)
  max_any = f[t].max() if t.any() else np.nan
  return float(monotone), float(max_any)


def tolerance_table(sp, table):
  """Rows of tolerance per (gait, duration, direction, phase), with signed forces (backward < 0).

  The cases are grouped by one stable sort on that key (the table's order kept inside a group),
  so a million-case table takes a second, not a pass over it per group."""
  gaits, n_d, n_dir, n_p = sp.gaits(), len(sp.durations), len(sp.directions), len(sp.phases)
  dur_idx = np.full(table["duration"].shape, -1, np.int64)
  for k, dur in enumerate(sp.durations):
    dur_idx[np.isclose(table["duration"], dur)] = k
  key = ((table["gait"].astype(np.int64) * n_d + dur_idx) * n_dir + table["direction"]) * n_p + table["phase"]
  key = np.where(dur_idx >= 0, key, -1)
  order = np.argsort(key, kind="stable")
  sorted_key = key[order]
  rows = []
  for g, (cond, vals) in enumerate(gaits):
    for k, dur in enumerate(sp.durations):
      for di, dname in enumerate(sp.directions):
        sign = 1.0 if dname == "forward" else -1.0
        for pi, ph in enumerate(sp.phases):
          want = ((g * n_d + k) * n_dir + di) * n_p + pi
          sel = order[np.searchsorted(sorted_key, want, "left") : np.searchsorted(sorted_key, want, "right")]
          st = table["status"][sel]
          mags = np.abs(table["force"][sel])
          run = (st != Status.UNVISITED) & (st != Status.NO_GAIT)
          tol = np.where(run, (st == Status.TOLERATED).astype(float), np.nan)
          mono, mx = tolerance(mags, tol)
          state = "ok" if run.any() else ("no_gait" if (st == Status.NO_GAIT).any() else "unvisited")
          rows.append(
            dict(
              gait=g,
              condition=cond,
              params=vals,
              duration_s=dur,
              direction=dname,
              phase_rad=ph,
              visited=state == "ok",
              state=state,
              monotone_N=sign * mono,
              max_tolerated_N=sign * mx,
            )
          )
  return rows


def summarize(sp, rows):
  """Per (gait, duration, direction): mean / max / min of the monotone tolerance over visited
  phases (the first fall: every smaller grid force tolerated too; `mean_tolerated_N`), and the mean
  of the other reading, the largest grid force tolerated at all (`max_tolerated_mean_N`; a phase
  that tolerated none counts 0)."""
  out = []
  keys = sorted({(r["gait"], r["duration_s"], r["direction"]) for r in rows})
  for g, dur, dname in keys:
    sel = [r for r in rows if (r["gait"], r["duration_s"], r["direction"]) == (g, dur, dname) and r["visited"]]
    cond, vals = sp.gaits()[g]
    entry = dict(
      gait=g,
      condition=cond,
      params=vals,
      duration_s=dur,
      direction=dname,
      phases_visited=len(sel),
      phases_total=len(sp.phases),
    )
    if sel:
      v = np.array([r["monotone_N"] for r in sel])
      ph = np.array([r["phase_rad"] for r in sel])
      mag = np.abs(v)
      largest = np.nan_to_num(np.array([r["max_tolerated_N"] for r in sel], float), nan=0.0)
      entry.update(
        mean_tolerated_N=float(v.mean()),
        max_tolerated_mean_N=float(largest.mean()),
        max_N=float(v[mag.argmax()]),
        max_at_rad=float(ph[mag.argmax()]),
        min_N=float(v[mag.argmin()]),
        min_at_rad=float(ph[mag.argmin()]),
      )
    else:
      entry.update(mean_tolerated_N=None, max_tolerated_mean_N=None)
    out.append(entry)
  return out


def headline(groups, conditions, durations):
  """The summary's headline: per condition and direction, the first gait's group (default
  parameters) at the swept duration nearest the paper's 0.1 s (headline_duration_s)."""
  dur = min(durations, key=lambda d: (abs(d - paper.PUSH_DURATION_S), d))
  doc = dict(headline_duration_s=dur)
  for cond in conditions:
    doc[cond] = {}
    for e in groups:
      if (
        e["condition"] == cond
        and e["gait"] == min(x["gait"] for x in groups if x["condition"] == cond)
        and e["duration_s"] == dur
      ):
        doc[cond][e["direction"]] = {
          k: e.get(k)
          for k in (
            "mean_tolerated_N",
            "max_tolerated_mean_N",
            "max_N",
            "max_at_rad",
            "min_N",
            "min_at_rad",
            "phases_visited",
          )
        }
  return doc


def summary_markdown(doc):
  """The headline table, ours beside the paper's."""
  durs = sorted({e["duration_s"] for e in doc.get("groups", [])})
  more = f" (of {len(durs)} durations swept; every one is in summary.json and tolerance.csv)" if len(durs) > 1 else ""
  lines = [
    f"## {doc['name']}: mean tolerated force over visited phases, pushes of {doc['headline_duration_s']:g} s{more}",
    "",
    f"{doc['cases']} cases ({doc['cases_run']} run) in {doc['wall_s']:.1f} s on {doc['device']}",
    "",
    "| condition | direction | first fall, mean [N] | largest tolerated, mean [N] | paper mean [N] | max [N] @ phase "
    "| min [N] @ phase | phases visited |",
    "| --- | --- | --- | --- | --- | --- | --- | --- |",
  ]
  for cond in ("reset", "no_reset"):
    for dname in ("forward", "backward"):
      e = doc.get(cond, {}).get(dname)
      if not e:
        continue
      ref = PAPER[cond][dname]
      if e["mean_tolerated_N"] is None:
        lines.append(f"| {cond} | {dname} | no visited phase | | {ref:+.2f} | | | 0 |")
        continue
      lines.append(
        f"| {cond} | {dname} | {e['mean_tolerated_N']:+.2f}{_within(e.get('mean_tolerated_N_interval'))} "
        f"| {_signed(e.get('max_tolerated_mean_N'))}{_within(e.get('max_tolerated_mean_N_interval'))} | {ref:+.2f} "
        f"| {e['max_N']:+.1f} @ "
        f"{e['max_at_rad']:.1f} | {e['min_N']:+.1f} @ {e['min_at_rad']:.1f} | {e['phases_visited']} |"
      )
  for dname in ("forward", "backward"):
    a, b = doc.get("reset", {}).get(dname), doc.get("no_reset", {}).get(dname)
    if a and b and a["mean_tolerated_N"] and b["mean_tolerated_N"]:
      r = doc.get("ratios", {}).get(dname, {})
      second = ""
      if a.get("max_tolerated_mean_N") and b.get("max_tolerated_mean_N"):
        second = f"; largest tolerated: {a['max_tolerated_mean_N'] / b['max_tolerated_mean_N']:.2f}"
        second += _within(r.get("largest_interval"), "")
      lines.append(
        f"\nratio with / without reset, {dname}: {a['mean_tolerated_N'] / b['mean_tolerated_N']:.2f}"
        f"{_within(r.get('first_fall_interval'), '')} (first fall){second}"
        f" (paper {PAPER['reset'][dname] / PAPER['no_reset'][dname]:.2f})"
      )
  rep = doc.get("replicates") or {}
  if rep.get("replicates", 1) > 1:
    lines.append(
      f"\n[intervals]: {rep['replicates']} numerical replicates of the {rep.get('boundary_cases')} cases near a"
      f" boundary (pushes (1 + k {rep.get('eps'):g}) times the force); {rep.get('method')}"
    )
  lines.append(f"\npaper extremes: {paper.EXTREMES}")
  lines += _per_parameter_set(doc)
  return "\n".join(lines) + "\n"


def _within(iv, fmt="+") -> str:
  return "" if not iv else f" [{iv[0]:{fmt}.2f}, {iv[1]:{fmt}.2f}]"


def _signed(x) -> str:
  return "" if x is None else f"{x:+.2f}"


def _per_parameter_set(doc) -> list:
  """Lines of a table of every parameter set's four means at the headline duration (none for a
  sweep of one set: the headline above is its own)."""
  groups = [e for e in doc.get("groups", []) if e["duration_s"] == doc["headline_duration_s"]]
  key = lambda e: tuple(sorted(e.get("params", {}).items()))
  sets = sorted({key(e) for e in groups})
  if len(sets) < 2:
    return []
  mean = {(key(e), e["condition"], e["direction"]): e["mean_tolerated_N"] for e in groups}
  cols = [(c, d) for c in ("reset", "no_reset") for d in ("forward", "backward") if any(k[1:] == (c, d) for k in mean)]
  head = f"The headline above is the first parameter set's; every one of the {len(sets)} (mean tolerated force, N):"
  names = " | ".join(f"{c} {d}" for c, d in cols)
  out = ["", head, "", f"| parameters | {names} |", "| --- |" + " --- |" * len(cols)]
  for s in sets:
    cells = [f"{mean[(s, c, d)]:+.2f}" if mean.get((s, c, d)) is not None else "" for c, d in cols]
    out.append(f"| {', '.join(f'{k} = {v:g}' for k, v in s)} | " + " | ".join(cells) + " |")
  return out


def read_tolerance(results_dir):
  """The rows of a results folder's tolerance.csv (results.summary.write_summary), as dicts of strings."""
  with open(os.path.join(results_dir, "tolerance.csv")) as f:
    return list(csv.DictReader(f))


class CompareError(ValueError):
  """Two sweeps that cannot be compared case by case."""


_INPUTS = ("condition", "params", "phase_rad", "duration_s", "direction", "force_N")


def _same_grid(res_a, res_b):
  n = res_a["status"].size
  if res_b["status"].size != n:
    raise CompareError(f"the sweeps have {n} and {res_b['status'].size} cases: not the same grid")
  for key in _INPUTS:
    a, b = res_a[key], res_b[key]
    same = np.isclose(a, b, atol=1e-6) if a.dtype.kind == "f" else (a == b)
    if not same.all():
      i = int(np.flatnonzero(~same)[0])
      raise CompareError(f"case {i} differs in {key} ({a[i]} vs {b[i]}): not the same grid")


def ran(res):
  """Per case of a results table: whether it was run (its phase visited, its gait walking)."""
  return ~np.isin(res["status"], NOT_RUN)


def boundary_band(res):
  """Each case's curve's boundary band in |force|: (lo, hi) per case, NaN for cases not run.

  A curve is one (condition, params, duration, direction, phase). lo is its monotone tolerance
  (the largest |force| below the smallest one that fell; 0 if that was the grid's smallest), hi
  the smallest |force| that fell above the largest tolerated one (inf if none fell there). Below
  lo every case was tolerated, above hi every case fell; inside, the outcome may alternate with
  force, and where it does not the band is the two cases either side of the boundary.
  """
  run = ran(res)
  mag = np.abs(res["force_N"])
  tol = res["status"] == Status.TOLERATED.label
  curve = np.zeros(mag.shape, np.int64)
  for k in ("condition", "params", "duration_s", "direction", "phase_rad"):  # one integer per curve
    values, idx = np.unique(res[k], return_inverse=True)
    curve = curve * values.size + idx.ravel()
  _, curve = np.unique(curve, return_inverse=True)
  curve = curve.ravel()
  n = int(curve.max()) + 1 if curve.size else 0

  def extreme(ufunc, init, sel):
    out = np.full(n, init)
    ufunc.at(out, curve[sel], mag[sel])
    return out

  first_fell = extreme(np.minimum, np.inf, run & ~tol)
  last_tol = extreme(np.maximum, -np.inf, run & tol)
  lo = np.maximum(extreme(np.maximum, -np.inf, run & tol & (mag < first_fell[curve])), 0.0)
  hi = extreme(np.minimum, np.inf, run & ~tol & (mag > last_tol[curve]))
  return np.where(run, lo[curve], np.nan), np.where(run, hi[curve], np.nan)


def compare(res_a, res_b, tol_a, tol_b, rounding=()) -> dict:
  """Case-by-case agreement of two sweeps of the same grid (e.g. tuned solver settings against
  MuJoCo's defaults): the share of cases run in both with the same outcome (per condition and
  direction too), and how far the tolerance curves lie apart, in newtons and in force steps.

  res_*: results tables (sweep.read_results_csv); tol_*: tolerance.csv rows (dicts of strings).
  boundary_band: outside a's boundary bands (`boundary_band`), and one and two force steps
  further out, the cases and b's agreement with a there.
  rounding: results tables of the same grid run with a's settings but other rounding (another
  linalg, card or batch size). A case whose outcome differs between a and any of them is
  rounding-sensitive: its outcome is decided by rounding, not by the settings. Then the doc also
  counts them (`rounding_sensitive`, each run's own agreement with a in `rounding_floor`) and
  gives b's agreement with a on the other cases (`same_outcome_robust`, `cases_differing_robust`).
  """
  n = res_a["status"].size
  _same_grid(res_a, res_b)
  run = ran(res_a) & ran(res_b)
  same = res_a["status"] == res_b["status"]
  robust = _rounding(res_a, rounding, run, same) if rounding else {}
  groups = {}
  for cond in sorted(set(res_a["condition"])):
    for dname in sorted(set(res_a["direction"])):
      sel = run & (res_a["condition"] == cond) & (res_a["direction"] == dname)
      if sel.any():
        groups[f"{cond}/{dname}"] = dict(cases=int(sel.sum()), same_outcome=float(same[sel].mean()))
  step = _force_steps(res_a)
  gaps, within = _curve_gaps(tol_a, tol_b, step)
  differ = np.flatnonzero(run & ~same)
  return dict(
    cases=n,
    cases_run_in_both=int(run.sum()),
    same_outcome=float(same[run].mean()) if run.any() else None,
    cases_differing=int(differ.size),
    first_differing=[int(i) for i in differ[:20]],
    groups=groups,
    force_step_N=step,
    curves=int(gaps.size),
    curves_within_one_step=int(within),
    curve_max_gap_N=float(gaps.max()) if gaps.size else None,
    curve_mean_gap_N=float(gaps.mean()) if gaps.size else None,
    boundary_band=_band_agreement(res_a, run, same, step),
    **robust,
  )


def _rounding(res_a, rounding, run, same) -> dict:
  """compare's rounding part: each rounding run's agreement with a, and b's on the cases no
  rounding run moves."""
  sensitive, floor = np.zeros(res_a["status"].size, bool), []
  for res_r in rounding:
    _same_grid(res_a, res_r)
    both = ran(res_a) & ran(res_r)
    differ_r = both & (res_a["status"] != res_r["status"])
    floor.append(
      dict(
        cases_run_in_both=int(both.sum()),
        cases_differing=int(differ_r.sum()),
        same_outcome=float(1 - differ_r.sum() / both.sum()) if both.any() else None,
      )
    )
    sensitive |= differ_r
  keep = run & ~sensitive
  return dict(
    rounding_floor=floor,
    rounding_sensitive=int((run & sensitive).sum()),
    cases_robust=int(keep.sum()),
    cases_differing_robust=int((keep & ~same).sum()),
    same_outcome_robust=float(same[keep].mean()) if keep.any() else None,
    differing_robust=[int(i) for i in np.flatnonzero(keep & ~same)[:20]],
  )


def _force_steps(res) -> dict:
  """The grid's force step per direction: the smallest gap between its magnitudes."""
  step = {}
  for dname in sorted(set(res["direction"])):
    mags = np.unique(np.round(np.abs(res["force_N"][res["direction"] == dname]), 6))
    step[dname] = float(np.diff(mags).min()) if mags.size > 1 else float("nan")
  return step


def _curve_gaps(tol_a, tol_b, step):
  """(|monotone_a - monotone_b| (K,) over the curves visited in both, how many within one step)."""
  key = lambda r: (r["condition"], r["params"], r["duration_s"], r["direction"], r["phase_rad"])
  tb = {key(r): r for r in tol_b}
  gaps, within = [], 0
  for r in tol_a:
    o = tb.get(key(r))
    if o is None or r["state"] != "ok" or o["state"] != "ok":
      continue
    gap = abs(float(r["monotone_N"]) - float(o["monotone_N"]))
    gaps.append(gap)
    st = step[r["direction"]]
    within += gap <= (st * (1 + 1e-6) if np.isfinite(st) else 1e-9)  # one force on the grid: equal or not
  return np.array(gaps), within


def _band_agreement(res_a, run, same, step) -> dict:
  """a's boundary bands: the cases inside them, and the agreement outside them and a margin of
  one and two force steps further out."""
  lo, hi = boundary_band(res_a)
  mag = np.abs(res_a["force_N"])
  case_step = np.zeros(mag.size)
  for dname, st in step.items():
    case_step[res_a["direction"] == dname] = st
  outside = []
  for m in (0, 1, 2):
    out = run & ((mag < lo - m * case_step - 1e-6) | (mag > hi + m * case_step + 1e-6))
    outside.append(
      dict(
        margin_steps=m,
        cases=int(out.sum()),
        cases_differing=int((out & ~same).sum()),
        same_outcome=float(same[out].mean()) if out.any() else None,
      )
    )
  width = (hi - lo)[run]
  width = width[np.isfinite(width)]
  return dict(
    cases_inside=int((run & (mag >= lo - 1e-6) & (mag <= hi + 1e-6)).sum()),
    outside=outside,
    width_median_N=float(np.median(width)) if width.size else None,
    width_max_N=float(width.max()) if width.size else None,
  )
