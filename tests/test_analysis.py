"""Tolerance extraction on hand-made survival tables."""

import math

import numpy as np

from mjxwalk.base import spec
from mjxwalk.base.status import Status
from mjxwalk.results import analysis, cases


def test_monotone_table():
  assert analysis.tolerance([1, 2, 3, 4], [1, 1, 1, 0]) == (3.0, 3.0)
  assert analysis.tolerance([1, 2, 3, 4], [1, 1, 1, 1]) == (4.0, 4.0)


def test_non_monotone_table():
  """A failure below a success: Fig. 3's value stops at the first failure; max_any sees past it."""
  assert analysis.tolerance([4, 1, 3, 2, 5], [1, 1, 0, 1, 0]) == (2.0, 4.0)


def test_smallest_fails_and_nothing_run():
  mono, mx = analysis.tolerance([1, 2], [0, 0])
  assert mono == 0.0 and math.isnan(mx)
  mono, mx = analysis.tolerance([1, 2], [np.nan, np.nan])
  assert math.isnan(mono) and math.isnan(mx)


def test_table_with_unvisited_phase():
  """Per phase and direction, unvisited phases are reported as such and left out of the mean."""
  sp = spec.parse(
    {
      "name": "t",
      "grid": {
        "force_N": [1.0, 2.0, 3.0],
        "phase_rad": [0.5, 1.5, 2.5],
        "direction": ["forward", "backward"],
        "condition": ["reset"],
      },
    }
  )
  t = cases.case_table(sp)
  status = np.full(t["force"].size, Status.TOLERATED)
  mag = np.abs(t["force"])
  fwd = t["direction"] == 0
  status[(t["phase"] == 0) & fwd & (mag == 3.0)] = Status.FELL  # forward at 0.5: 2 N
  status[(t["phase"] == 0) & ~fwd & (mag == 2.0)] = Status.FELL  # backward at 0.5: 1 N, 3 N tolerated
  status[t["phase"] == 1] = Status.UNVISITED
  table = dict(t, status=status)
  rows = analysis.tolerance_table(sp, table)
  by = {(r["direction"], r["phase_rad"]): r for r in rows}
  assert by[("forward", 0.5)]["monotone_N"] == 2.0
  assert by[("backward", 0.5)]["monotone_N"] == -1.0 and by[("backward", 0.5)]["max_tolerated_N"] == -3.0
  assert by[("forward", 1.5)]["state"] == "unvisited" and math.isnan(by[("forward", 1.5)]["monotone_N"])
  assert by[("forward", 2.5)]["monotone_N"] == 3.0
  s = {e["direction"]: e for e in analysis.summarize(sp, rows)}
  assert s["forward"]["mean_tolerated_N"] == 2.5 and s["forward"]["phases_visited"] == 2
  assert s["backward"]["mean_tolerated_N"] == -2.0
  # the second reading, the largest force tolerated at all: backward at 0.5 is -3 (not -1), so -3
  # and -3 average to -3 where the first fall gives -2; forward is monotone, so both read 2.5
  assert s["backward"]["max_tolerated_mean_N"] == -3.0 and s["forward"]["max_tolerated_mean_N"] == 2.5


def test_headline_is_at_the_duration_nearest_the_papers():
  """Several push durations swept: the headline means are the ones at the duration nearest 0.1 s."""
  groups = [
    dict(
      gait=0,
      condition="reset",
      direction="forward",
      duration_s=d,
      mean_tolerated_N=m,
      max_N=m,
      max_at_rad=0.0,
      min_N=m,
      min_at_rad=0.0,
      phases_visited=3,
    )
    for d, m in ((0.02, 40.0), (0.1, 27.5), (0.38, 8.1))
  ]
  doc = analysis.headline(groups, ["reset"], [0.02, 0.1, 0.38])
  assert doc["headline_duration_s"] == 0.1 and doc["reset"]["forward"]["mean_tolerated_N"] == 27.5
  assert analysis.headline(groups, ["reset"], [0.02, 0.38])["reset"]["forward"]["mean_tolerated_N"] == 40.0
  md = analysis.summary_markdown(dict(doc, name="x", cases=3, cases_run=3, wall_s=1.0, device="cpu", groups=groups))
  assert "pushes of 0.1 s (of 3 durations swept" in md and "+27.50" in md


def test_summary_lists_every_parameter_set():
  """A sweep of two kappa_ref values, both conditions: summary.md names the headline as the first
  set's and tabulates the four means of each, sorted by value (5 before 20)."""
  groups = [
    dict(
      gait=g,
      params={"kappa_ref": k},
      condition=c,
      direction=d,
      duration_s=0.1,
      mean_tolerated_N=m if d == "forward" else -m / 4,
      max_N=m,
      max_at_rad=0.0,
      min_N=m,
      min_at_rad=0.0,
      phases_visited=3,
    )
    for g, (k, c, m) in enumerate(
      ((5.0, "reset", 4.0), (20.0, "reset", 6.0), (5.0, "no_reset", 2.0), (20.0, "no_reset", 3.0))
    )
    for d in ("forward", "backward")
  ]
  doc = analysis.headline(groups, ["reset", "no_reset"], [0.1])
  md = analysis.summary_markdown(dict(doc, name="k", cases=8, cases_run=8, wall_s=1.0, device="cpu", groups=groups))
  assert "the first parameter set's; every one of the 2" in md
  assert "| kappa_ref = 5 | +4.00 | -1.00 | +2.00 | -0.50 |" in md
  assert md.index("kappa_ref = 5 |") < md.index("kappa_ref = 20 | +6.00 | -1.50 | +3.00 | -0.75 |")
  one = [dict(e, params={}) for e in groups if e["params"]["kappa_ref"] == 5.0]
  md1 = analysis.summary_markdown(dict(doc, name="k", cases=4, cases_run=4, wall_s=1.0, device="cpu", groups=one))
  assert "parameter set" not in md1


def _results(curves):
  """A results table (as store.read_results_csv gives it) from {(direction, phase): [(force, status)]}."""
  rows = [(d, ph, f, st) for (d, ph), cases in curves.items() for f, st in cases]
  col = lambda k: np.array([r[k] for r in rows])
  return dict(
    condition=np.array(["reset"] * len(rows)),
    params=np.array([""] * len(rows)),
    duration_s=np.full(len(rows), 0.1),
    direction=col(0),
    phase_rad=col(1).astype(float),
    force_N=col(2).astype(float),
    status=col(3),
  )


def test_boundary_band_of_alternating_monotone_and_edge_curves():
  """The band runs from the monotone tolerance to the first fall above the last tolerated force;
  a curve that never alternates has the two cases either side of its boundary."""
  T, F = "tolerated", "fell"
  res = _results(
    {
      ("forward", 0.5): [(f, s) for f, s in zip(range(1, 11), [T, T, T, T, F, T, F, T, F, F])],  # band 4-9
      ("forward", 1.5): [(f, s) for f, s in zip(range(1, 6), [T, T, F, F, F])],  # band 2-3
      ("backward", 0.5): [(-f, s) for f, s in zip(range(1, 4), [T, T, T])],  # all tolerated: 3 to inf
      ("backward", 1.5): [(-f, s) for f, s in zip(range(1, 4), [F, T, F])] + [(-4.0, "unvisited")],  # 0-3
    }
  )
  lo, hi = analysis.boundary_band(res)
  curve = lambda d, ph: (res["direction"] == d) & (res["phase_rad"] == ph)
  for (d, ph), (l, h) in {
    ("forward", 0.5): (4, 9),
    ("forward", 1.5): (2, 3),
    ("backward", 0.5): (3, np.inf),
    ("backward", 1.5): (0, 3),
  }.items():
    run = curve(d, ph) & (res["status"] != "unvisited")
    assert (lo[run] == l).all() and (hi[run] == h).all(), (d, ph)
  assert np.isnan(lo[res["status"] == "unvisited"]).all()


def test_compare_counts_agreement_outside_the_boundary_bands():
  """Flips inside a's band and far below it: only the far one counts outside, and each margin of
  force steps drops the cases it passes."""
  T, F = "tolerated", "fell"
  a = _results({("forward", 0.5): [(f, s) for f, s in zip(range(1, 11), [T, T, T, T, F, T, F, F, F, F])]})  # 4-7
  b = dict(a, status=a["status"].copy())
  b["status"][[0, 5]] = F  # 1 N (outside), 6 N (inside)
  doc = analysis.compare(a, b, [], [])
  bb = doc["boundary_band"]
  assert doc["cases_differing"] == 2 and bb["cases_inside"] == 4 and bb["width_median_N"] == 3.0
  assert [(o["margin_steps"], o["cases"], o["cases_differing"]) for o in bb["outside"]] == [
    (0, 6, 1),
    (1, 4, 1),
    (2, 2, 1),
  ]
  assert bb["outside"][0]["same_outcome"] == 5 / 6
