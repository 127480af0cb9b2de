"""`mjxwalk calibrate CONFIG --out DIR`: the CMA-ES search for the model whose reduced Fig. 3 is
the paper's (calibration.py), resumable from its candidates.csv, and what it found: search.json,
the best model as an MJCF, a sensitivity table and a plot of the search."""

import hashlib
import json
import math
import os
import sys
import time

from mjxwalk.base import files, paper
from mjxwalk.base.axes import DEFAULT_MODEL
from mjxwalk.cli.args import MODEL_HELP, count, robot

TABLE = "candidates.csv"


def add_parser(sub):
  """The `calibrate` subcommand on the parser's subparsers."""
  s = sub.add_parser(
    "calibrate", help="search the model's physical parameters (CMA-ES) for the paper's Fig. 3 (a config's [search])"
  )
  s.add_argument("config", help="a sweep config with a [search] table (sweeps/calibrate*.toml)")
  s.add_argument("--out", required=True, metavar="DIR")
  s.add_argument("--generations", type=count("--generations", 1, 100000), default=None, help="default: the config's")
  s.add_argument("--population", type=count("--population", 2, 100000), default=None, help="default: the config's")
  s.add_argument("--model", "--robot", type=robot, default=None, help="the robot the search starts from: " + MODEL_HELP)
  s.add_argument("--chunk", type=count("--chunk"), default=256, help="rollouts per batch")
  s.add_argument("--resume", action="store_true", help="continue the search in DIR from its candidates.csv")
  s.add_argument(
    "--rescore",
    type=count("--rescore", 0),
    default=4,
    metavar="K",
    help="score the K best again with every phase 0.05 rad later, the best taken by the mean of both losses"
    " (0: the search's best)",
  )
  s.add_argument(
    "--rescore-solver",
    choices=("default", "fast"),
    default="default",
    help="the solver of that second score: MuJoCo's own (as the paper-resolution sweeps), or the search's",
  )
  s.add_argument("--no-sensitivity", action="store_true", help="skip the sensitivity table around the best")
  s.add_argument(
    "--slices",
    type=count("--slices", 0, 64),
    default=0,
    metavar="K",
    help="the loss along each axis through the best at K values",
  )
  s.add_argument("--quiet", action="store_true", help="no progress bar")
  s.add_argument("--force", action="store_true", help="run even past the size guard (docs/config.md)")
  s.set_defaults(fn=cmd_calibrate)


def _config_hash(sp) -> str:
  """Identifies a search: its config as it runs (the search, the grid, the protocol, the model)
  and the loss's version."""
  from mjxwalk.core import biped
  from mjxwalk.search import calibration

  doc = dict(sp.to_dict(), loss_version=calibration.LOSS_VERSION)
  if doc.get("model_file"):  # a shipped name as it is, a file of one's own by its content
    doc["model_file"] = biped.model_identity(doc["model_file"])
  return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:16]


def _write_rows(path, rows, axes):
  """Every candidate, one line each (gen, index, genes, values, metrics, loss terms, fitness)."""
  from mjxwalk.search import calibration

  names = sorted(axes)
  terms = sorted(k for k in rows[0] if k.startswith("loss_"))
  head = ["gen", "index", *(f"x_{n}" for n in names), *names, *calibration.METRICS, *terms, "fitness"]
  lines = [",".join(head)]
  for r in sorted(rows, key=lambda r: (r["gen"], r["index"])):
    vals = [r["gen"], r["index"], *r["genes"], *(r["values"][n] for n in names)]
    vals += [r.get(k, float("nan")) for k in calibration.METRICS] + [r[k] for k in terms] + [r["fitness"]]
    lines.append(",".join(repr(float(v)) if isinstance(v, float) else str(v) for v in vals))
  files.write_text(path, "\n".join(lines) + "\n")


def read_rows(path, axes):
  """The rows of a candidates.csv, as search() gives them; ValueError names the line at fault."""
  names, k = sorted(axes), len(axes)
  head, table = files.read_numbers(path)
  want = ["gen", "index", *(f"x_{n}" for n in names), *names]
  if head[: len(want)] != want or head[-1] != "fitness":
    raise ValueError(f"{path}: its columns are not this search's ({', '.join(want)}, ..., fitness)")
  rows = []
  for v in table:
    row = dict(gen=int(v[0]), index=int(v[1]), genes=v[2 : 2 + k], values=dict(zip(names, v[2 + k : 2 + 2 * k])))
    row.update(zip(head[2 + 2 * k :], v[2 + 2 * k :]))
    rows.append(row)
  return rows


def _open(a, sp):
  """(the rows done so far in --out with --resume, the seconds the search ran before), after
  checking the folder may take this search."""
  os.makedirs(a.out, exist_ok=True)
  meta, table = os.path.join(a.out, "search.json"), os.path.join(a.out, TABLE)
  h = _config_hash(sp)
  old, before, doc = None, 0.0, {}
  if os.path.exists(meta):
    try:
      with open(meta, encoding="utf-8") as f:
        doc = json.load(f)
      old = doc.get("config_hash")
      before = float(doc.get("search_s", (doc.get("cost") or {}).get("search_s", 0.0)))
    except (ValueError, TypeError, UnicodeDecodeError, AttributeError):
      doc = {}
    if old is not None and old != h:
      raise ValueError(f"{a.out} holds a search of another config or loss; choose another --out")
  if os.path.exists(table) and not a.resume:
    raise ValueError(f"{a.out} already holds a search ({TABLE}); pass --resume to continue it, or choose another --out")
  done = read_rows(table, sp.search["axes"]) if a.resume and os.path.exists(table) else []
  before = before if done else 0.0
  warm = dict(guess=doc.get("line_guess")) if done and old is not None and doc.get("line_guess") else {}
  _write_running(a.out, sp, before, warm)
  return done, before, warm


def _write_running(out, sp, seconds, warm=None):
  """search.json while the search runs: its identity, its seconds so far (over every run) and the
  "bisect-warm" scorer's guess for the next generation (calibration.search's warm)."""
  doc = dict(config_hash=_config_hash(sp), config=sp.to_dict(), status="running", search_s=seconds)
  if (warm or {}).get("guess") is not None:
    doc["line_guess"] = warm["guess"]
  files.write_json(os.path.join(out, "search.json"), doc)


def _best(rows):
  return min(rows, key=lambda r: r["fitness"])


def cmd_calibrate(a):
  import dataclasses

  from tqdm import tqdm

  from mjxwalk.base import host, spec
  from mjxwalk.plots import calibration as plot
  from mjxwalk.robot import gait, variants
  from mjxwalk.search import calibration

  sp = spec.load(a.config)
  if not sp.search:
    raise spec.SpecError(f"{a.config}: [search] is missing (population, generations, axes)")
  if a.generations or a.population:
    s = dict(sp.search, generations=a.generations or sp.search["generations"])
    sp = dataclasses.replace(sp, search=dict(s, population=a.population or s["population"]))
  sp = gait.with_model(sp, spec.robot_file(a.model) if a.model else "")  # with the controller values it carries
  from mjxwalk.engine import guards

  pop, n_ph = sp.search["population"], len(sp.phases) + len(calibration.SHOWCASES)
  largest = max((("search.population", pop), ("grid.phase_rad", len(sp.phases))), key=lambda kv: kv[1])
  guards.run(f"calibrate {sp.name!r}", pop * _cases(sp), 3 * pop, n_ph, a.chunk, largest, sp.model_file, a.force)
  try:
    done, before, warm = _open(a, sp)
  except (ValueError, UnicodeDecodeError) as e:
    print(f"mjxwalk calibrate: error: {e}", file=sys.stderr)
    return 2
  t0 = time.time()
  s, axes = sp.search, sp.search["axes"]
  total = s["population"] * s["generations"]
  bar = tqdm(total=total, initial=len(done), desc="calibrate", unit="candidate", disable=a.quiet, file=sys.stderr)

  def save(rows):  # the table, and the search's seconds so far (a resumed search adds to them)
    _write_rows(os.path.join(a.out, TABLE), rows, axes)
    _write_running(a.out, sp, before + time.time() - t0, warm)
    bar.update(len(rows) - bar.n)
    bar.set_postfix(best=f"{_best(rows)['fitness']:.3f}")

  spent, final = {}, {}
  rows = calibration.search(sp, done, save, chunk=a.chunk, spent=spent, final=final, warm=warm)
  bar.close()
  t_search = before + time.time() - t0  # over every run of this search
  best = _best(rows)
  base = calibration.fixed_values(sp)
  name = sp.model_file or DEFAULT_MODEL
  proto, pad = calibration.protocol(sp), s["population"]
  scorer = s["scorer"]
  rescored = []
  if a.rescore:
    rescored = calibration.rescore(
      rows, a.rescore, proto, base, a.chunk, name, pad, scorer=scorer, solver=a.rescore_solver
    )
  if rescored:  # the best by the mean of its two scores
    best = next(r for r in rows if (r["gen"], r["index"]) == (rescored[0]["gen"], rescored[0]["index"]))
  controller, values = spec.SweepSpec.split({**base, **best["values"]})
  doc = dict(
    config_hash=_config_hash(sp),
    config=sp.to_dict(),
    status="done",
    candidates=len(rows),
    best=best,
    rescored=rescored,  # the search's best few scored again, ranked by the mean of both losses
    rescore_solver=a.rescore_solver if a.rescore else None,
    model_values=values,
    distribution=calibration.distribution(final, axes),  # CMA-ES's last mean, spread and correlations
    controller_values=controller,  # [params] to walk the calibrated robot with (none if only [model] was searched)
    shipped=variants.shipped(name),
    paper=dict(tolerance=paper.TOLERANCE, ratio=calibration.PAPER_RATIO, period_s=paper.GAIT["period_s"]),
    cost=dict(
      device=host.device_name(),
      search_s=t_search,
      cases_per_candidate=_cases(sp),
      scorer=s["scorer"],
      steps_this_run=spent,  # physics steps of the candidates this run evaluated (scoring.evaluate_gaits)
    ),
  )
  if not a.no_sensitivity:
    sens, centre = calibration.sensitivity(
      best["values"], axes, proto, base, chunk=a.chunk, name=name, pad_to=pad, scorer=scorer
    )
    _write_sensitivity(os.path.join(a.out, "sensitivity.csv"), sens, centre)
    doc["sensitivity_centre"] = centre
  if a.slices:
    sl = calibration.slices(best["values"], axes, proto, base, a.slices, a.chunk, name, pad, scorer)
    _write_slices(os.path.join(a.out, "slices.csv"), sl)
    plot.slices(sl, best, axes, os.path.join(a.out, "slices.png"))
    doc["slices"] = dict(k=a.slices, candidates=len(sl))
  doc["cost"]["total_s"] = before + time.time() - t0
  again = f" ({rescored[0]['rescored']:.4f} scored again)" if rescored else ""
  header = f"mjxwalk calibrate {a.config}: best of {len(rows)} candidates, loss {best['fitness']:.4f}{again}"
  text = variants.annotated_xml(header, values, name, controller)  # the controller values as its custom numerics
  files.write_text(os.path.join(a.out, "biped_calibrated.xml"), text)
  files.write_json(os.path.join(a.out, "search.json"), doc)
  plot.search(rows, os.path.join(a.out, "search.png"))
  plot.pareto(rows, os.path.join(a.out, "pareto.png"))
  _write_front(os.path.join(a.out, "front.csv"), plot.front(rows), axes)
  print(header)
  for k in calibration.METRICS[:4]:
    print(f"  {k}: {best[k]:+.2f} N")
  print(
    f"  forward max/min {best['forward_ratio']:.2f}, step period {best['period_s']:.3f} s"
    f" ({best['robot_period_s']:.3f} s at alpha {calibration.ROBOT['alpha']}) -> {a.out}"
  )
  return 0


def draw(folder, out=None) -> int:
  """`mjxwalk figure calibration DIR`: search.png redrawn from DIR's search.json and candidates.csv."""
  from mjxwalk.plots import calibration as plot

  try:
    with open(os.path.join(folder, "search.json"), encoding="utf-8") as f:
      axes = json.load(f)["config"]["search"]["axes"]
    rows = read_rows(os.path.join(folder, TABLE), axes)
  except (OSError, ValueError, KeyError, TypeError, UnicodeDecodeError) as e:
    print(f"mjxwalk figure: error: {folder} is not a finished calibrate folder ({str(e)[:120]})", file=sys.stderr)
    return 2
  out = out or os.path.join(folder, "search.png")
  plot.search(rows, out)
  plot.pareto(rows, os.path.join(os.path.dirname(out) or ".", "pareto.png"))
  print(f"wrote {out} (+ .pdf)")
  return 0


def _cases(sp) -> int:
  """Rollouts per candidate: 2 conditions x (phases x forces, the showcases, one unpushed walk), and
  the unpushed walk at the robot's settings."""
  from mjxwalk.search import calibration

  n_f = len(sp.forces["forward"]) + len(sp.forces["backward"])
  return 2 * (len(sp.phases) * n_f + len(calibration.SHOWCASES) + 1) + 1


def _write_sensitivity(path, rows, centre):
  """sensitivity.csv: per axis and direction, each metric's change from the best's."""
  from mjxwalk.search import calibration

  keys = [*calibration.METRICS[:7], "loss"]
  lines = ["axis,value," + ",".join(f"d_{k}" for k in keys)]
  for r in rows:
    d = [r[k] - centre[k] if math.isfinite(r[k]) and math.isfinite(centre[k]) else float("nan") for k in keys]
    lines.append(f"{r['axis']},{r['value']:.6g}," + ",".join(f"{x:.4g}" for x in d))
  files.write_text(path, "\n".join(lines) + "\n")


def _write_slices(path, rows):
  """slices.csv: axis, value, the metrics and the loss of every point of every slice."""
  from mjxwalk.search import calibration

  keys = [*calibration.METRICS, "loss"]
  lines = ["axis,value," + ",".join(keys)] + [
    f"{r['axis']},{r['value']:.6g}," + ",".join(f"{r[k]:.6g}" for k in keys) for r in rows
  ]
  files.write_text(path, "\n".join(lines) + "\n")


def _write_front(path, rows, axes):
  """front.csv: the candidates of the search's front (plots.calibration.front), best means first."""
  keys = ["gen", "index", "fitness", "means_log_error", "forward_ratio", "fig5_reset_fell", "fig5_margin_N"]
  lines = [",".join(keys + sorted(axes))]
  for r in rows:
    lines.append(
      ",".join(f"{r.get(k, float('nan')):.6g}" for k in keys)
      + ","
      + ",".join(f"{r['values'][n]:.6g}" for n in sorted(axes))
    )
  files.write_text(path, "\n".join(lines) + "\n")
