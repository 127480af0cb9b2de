"""`mjxwalk cycle-map --gaits GSN_DIR --out DIR`: each walking gait of a gsn-map result's spectral
radius (mid-stance section) and measured decay, correlated with its tolerated push beside its GSN
(cycle_map.py): cycle_rows.json (a row a gait, resumable), cycle_map.json, .csv and .png."""

import argparse
import json
import os
import sys
import time

from mjxwalk.base import files
from mjxwalk.cli.args import count, number_list, positive_float

ROWS = "cycle_rows.json"


def add_parser(sub):
  """The `cycle-map` subcommand on the parser's subparsers."""
  from mjxwalk.cycle import cycle_map as cm

  s = sub.add_parser(
    "cycle-map", help="the spectral radius and measured decay against the tolerated push over gsn-map's gaits"
  )
  s.add_argument(
    "--from",
    "--gaits",
    dest="gaits",
    required=True,
    metavar="GSN_DIR",
    help="a `cycle gsn` result folder (its gsn_map.json)",
  )  # --gaits: the earlier name (a count in `cycle gsn`, so the folder has its own name here)
  s.add_argument("--out", required=True, metavar="DIR")
  s.add_argument("--sigmas", type=number_list("--sigmas", positive=True), default=list(cm.SIGMAS),
                 help="difference sizes tried in turn until a fit reaches R^2 0.8, band units")  # fmt: skip
  s.add_argument("--pairs", type=count("--pairs", 16, 65536), default=cm.PAIRS, help="difference pairs a gait")
  s.add_argument("--repeats", type=count("--repeats", 2, 4096), default=cm.REPEATS, help="starts per decay push")
  s.add_argument("--strides", type=count("--strides", 3, 200), default=cm.STRIDES, help="strides a transient runs")
  s.add_argument("--settle", type=positive_float("--settle"), default=cm.SETTLE_S, help="s walked before the section")
  s.add_argument("--limit", type=count("--limit", 1), default=None, help="only the first N walking gaits")
  s.add_argument("--seed", type=count("--seed", 0), default=0)
  s.add_argument("--resume", action="store_true", help="continue in DIR from its " + ROWS)
  s.add_argument("--figure-only", action="store_true", help=argparse.SUPPRESS)  # `mjxwalk figure` redraws
  s.add_argument("--quiet", action="store_true", help="no progress bar")
  s.set_defaults(fn=cmd_cycle_map)


def _fail(msg):
  print(f"mjxwalk cycle-map: error: {msg}", file=sys.stderr)
  return 2


def _read(path, what):
  with open(path, encoding="utf-8") as f:
    doc = json.load(f)
  if not isinstance(doc, dict) or not isinstance(doc.get(what), list):
    raise ValueError(f"no {what!r} list")
  return doc


def _say(doc):
  for metric, by in doc["correlation"].items():
    for d, c in by.items():
      al = c["all"]
      lo, hi = al["ci95"]
      print(f"{metric} vs mean {d} tolerance: rho {al['rho']:+.2f} [{lo:+.2f}, {hi:+.2f}], n {al['n']}")


def cmd_cycle_map(a):
  from tqdm import tqdm

  from mjxwalk.base import host
  from mjxwalk.cli.limit_cycle import _header
  from mjxwalk.core import biped, rollout
  from mjxwalk.cycle import cycle_map, stability
  from mjxwalk.plots import stability as plot

  png = os.path.join(a.out, "cycle_map.png")
  if a.figure_only:
    try:
      doc = _read(os.path.join(a.out, "cycle_map.json"), "rows")
      plot.cycle_map_figure(doc, png)
    except (OSError, ValueError, KeyError, TypeError) as e:
      return _fail(f"--figure-only: {a.out}/cycle_map.json: {e}")
    _say(doc)
    return 0
  try:
    gsn_doc = _read(os.path.join(a.gaits, "gsn_map.json"), "rows")
    gaits = cycle_map.walking(gsn_doc)
  except (OSError, ValueError, KeyError, TypeError) as e:
    return _fail(f"--gaits: {a.gaits}/gsn_map.json is not a gsn-map result ({e})")
  if not gaits:
    return _fail(f"--gaits: {a.gaits}/gsn_map.json has no gait that walks with a GSN")
  gaits = gaits[: a.limit] if a.limit else gaits
  model = gsn_doc.get("model", biped.DEFAULT_MODEL)
  ident = dict(gaits=os.path.normpath(a.gaits), gsn_commit=gsn_doc.get("commit"), n=len(gaits), sigmas=list(a.sigmas),
               pairs=a.pairs, repeats=a.repeats, strides=a.strides, settle=a.settle, seed=a.seed)  # fmt: skip
  try:
    done, before = files.resume_rows(a.out, ROWS, ident, a.resume, "a cycle map")
  except ValueError as e:
    return _fail(e)
  t0 = time.time()
  m, _ = cycle_map.params(gaits[0], model)
  ix, mx = biped.Index.of(m), rollout.put_model(m)
  lay = stability.layout(m, ix)
  rows = list(done)
  for g in tqdm(gaits[len(done) :], desc="cycle-map", unit="gait", disable=a.quiet, file=sys.stderr):
    _, p = cycle_map.params(g, model)
    res = cycle_map.gait_cycle(m, mx, ix, lay, p, tuple(a.sigmas), a.pairs, cycle_map.PUSHES, a.repeats,
                               a.strides, a.settle, a.seed + g["index"])  # fmt: skip
    keep = ("index", "K0", "alpha", "kappa_ref", "mean_forward_N", "mean_backward_N", "lines_at_ceiling", "gsn")
    rows.append(dict({k: g[k] for k in keep}, **res))
    files.write_json(os.path.join(a.out, ROWS), dict(identity=ident, rows=rows, search_s=before + time.time() - t0))
  doc = dict(
    gaits_from=dict(folder=a.gaits, commit=gsn_doc.get("commit"), design=gsn_doc.get("design"), walking=len(gaits)),
    model=model, solver="searches' (scoring.SOLVER)", timestep_s=float(m.opt.timestep), identity=ident,
    pushes=[list(pu) for pu in cycle_map.PUSHES], rows=rows, **cycle_map.correlations(rows, a.seed),
  )  # fmt: skip
  doc.update(_header(t0), seconds=before + time.time() - t0, device=host.device_name())
  files.write_json(os.path.join(a.out, "cycle_map.json"), doc)
  skip = ("radius_draws", "radius_p5_p95", "decay_rates", "decay_runs", "fits")
  keys = [k for k in dict.fromkeys(k for r in rows for k in r) if k not in skip]  # every row's keys, in order
  lines = [",".join(keys)] + [",".join(str(r.get(k, "")) for k in keys) for r in rows]
  files.write_text(os.path.join(a.out, "cycle_map.csv"), "\n".join(lines) + "\n")
  plot.cycle_map_figure(doc, png)
  _say(doc)
  print(f"{doc['fitted']} of {len(rows)} gaits fitted with R^2 >= {doc['r2_min']}; wrote {a.out}/cycle_map.json")
  return 0
