"""`mjxwalk profile CONFIG --out DIR`: the calibration loss's profile along each of a search's axes
around its start (profiles.py): profile_rows.json (every candidate, resumable), profile.json (each
point's profile value, the noise, a verdict per axis), profile.csv and profile.png."""

import argparse
import json
import os
import sys
import time

from mjxwalk.base import files
from mjxwalk.cli.args import MODEL_HELP, count, positive_float, robot

ROWS = "profile_rows.json"
SHIFT = 0.05  # rad: the second score's phase shift (calibration.rescore's)


def add_parser(sub):
  """The `profile` subcommand on the parser's subparsers."""
  s = sub.add_parser(
    "profile", help="the calibration loss profiled along each searched axis (each point re-optimised by a short search)"
  )
  s.add_argument("config", help="a sweep config with a [search] table (sweeps/calibrate*.toml)")
  s.add_argument("--out", required=True, metavar="DIR")
  s.add_argument("--model", "--robot", type=robot, default=None, help="the centre: " + MODEL_HELP)
  s.add_argument("--axes", default=None, metavar="A,B", help="the axes to profile (default: every searched axis)")
  s.add_argument("--values", type=count("--values", 2, 64), default=5, help="points per axis, evenly over its box")
  s.add_argument("--population", type=count("--population", 2, 4096), default=8, help="each point's search")
  s.add_argument("--generations", type=count("--generations", 0, 1000), default=2, help="each point's search")
  s.add_argument("--sigma", type=positive_float("--sigma"), default=0.15, help="initial step, a share of each box")
  s.add_argument("--seed", type=count("--seed", 0), default=0)
  s.add_argument("--chunk", type=count("--chunk"), default=256, help="rollouts per batch")
  s.add_argument("--resume", action="store_true", help="continue the profiles in DIR from its " + ROWS)
  s.add_argument("--quiet", action="store_true", help="no progress bar")
  s.add_argument(
    "--figure-only",
    action="store_true",
    help=argparse.SUPPRESS,  # `mjxwalk figure profile DIR` redraws
  )
  s.add_argument("--force", action="store_true", help="run even past the size guard (docs/config.md)")
  s.set_defaults(fn=cmd_profile)


def _axes(a, sp) -> list:
  """The profiled axes, checked against the config's."""
  have = sorted(sp.search["axes"])
  if len(have) < 2:
    raise ValueError(f"{a.config}: [search.axes] has {len(have)} axis; a profile needs 2 or more")
  if a.axes is None:
    return have
  names = [n.strip() for n in a.axes.split(",") if n.strip()]
  bad = [n for n in names if n not in have]
  if bad or not names:
    raise ValueError(f"--axes: {a.axes!r} names {', '.join(bad) or 'no axis'}; allowed: {', '.join(have)}")
  return sorted(set(names))


def _identity(a, sp, names, centre) -> dict:
  from mjxwalk.cli.calibrate import _config_hash

  return dict(
    config_hash=_config_hash(sp),
    axes=names,
    values=a.values,
    population=a.population,
    generations=a.generations,
    sigma=a.sigma,
    seed=a.seed,
    centre={k: round(v, 9) for k, v in centre.items()},
  )


def _open(a, ident):
  """The rows done so far (--resume), after checking DIR may take this run (files.resume_rows)."""
  return files.resume_rows(a.out, ROWS, ident, a.resume, "profiles", "another config, centre or settings")


def _redraw(a) -> int:
  """--figure-only: the verdicts recomputed from profile.json's points and noise, and the plot."""
  from mjxwalk.base import spec
  from mjxwalk.plots import calibration as plot
  from mjxwalk.search import profiles

  path = os.path.join(a.out, "profile.json")
  try:
    with open(path, encoding="utf-8") as f:
      doc = json.load(f)
    names = doc["identity"]["axes"]
  except (OSError, ValueError, KeyError, TypeError) as e:
    print(f"mjxwalk profile: error: --figure-only: {path}: {e}", file=sys.stderr)
    return 2
  doc["verdicts"] = profiles.verdicts(
    doc["points"], doc["noise"]["sd"], names, pool=profiles.differences(doc["points"])
  )
  files.write_json(path, doc)
  plot.profiles(doc, spec.load(a.config).search["axes"], os.path.join(a.out, "profile.png"))
  _say(doc)
  return 0


def _say(doc):
  print(f"mjxwalk profile {doc['config']}: {len(doc['points'])} points, {doc['cost']['candidates']} candidates")
  print(f"  noise sd {doc['noise']['sd']:.3f} ({doc['noise']['pairs']} pairs)")
  for n, v in doc["verdicts"].items():
    print(f"  {n}: {v['verdict']} (relief {v['relief']:.3f}, p {v['p']:.3g}, lowest at {v['argmin']:.4g})")


def cmd_profile(a):
  from tqdm import tqdm

  from mjxwalk.base import host, spec
  from mjxwalk.base.axes import DEFAULT_MODEL
  from mjxwalk.engine import guards
  from mjxwalk.plots import calibration as plot
  from mjxwalk.robot import gait
  from mjxwalk.search import calibration, profiles

  if a.figure_only:
    return _redraw(a)
  sp = spec.load(a.config)
  if not sp.search:
    raise spec.SpecError(f"{a.config}: [search] is missing (population, generations, axes)")
  sp = gait.with_model(sp, spec.robot_file(a.model) if a.model else "")
  axes, name = sp.search["axes"], sp.model_file or DEFAULT_MODEL
  try:
    names = _axes(a, sp)
  except ValueError as e:
    print(f"mjxwalk profile: error: {e}", file=sys.stderr)
    return 2
  centre = calibration.decode(calibration.encode(calibration.start_values(sp, name), axes), axes)[0]
  pts = profiles.points(axes, names, a.values)
  batch = len(pts) * a.population
  from mjxwalk.cli.calibrate import _cases

  guards.run(f"profile {sp.name!r}", batch * _cases(sp), 3 * batch, len(sp.phases) + 2, a.chunk,
             ("--values x --population", batch), sp.model_file, a.force)  # fmt: skip
  ident = _identity(a, sp, names, centre)
  try:
    done, before = _open(a, ident)
  except ValueError as e:
    print(f"mjxwalk profile: error: {e}", file=sys.stderr)
    return 2
  base, proto = calibration.fixed_values(sp), calibration.protocol(sp)
  spent, warm, t0 = {}, {}, time.time()
  score = calibration.scorer_fn(proto, base, a.chunk, name, sp.search["scorer"], warm, spent)
  total = len(pts) * (1 + a.population * a.generations)
  bar = tqdm(total=total, initial=len(done), desc="profile", unit="candidate", disable=a.quiet, file=sys.stderr)

  def save(rows):
    files.write_json(os.path.join(a.out, ROWS), dict(identity=ident, rows=rows, search_s=before + time.time() - t0))
    bar.update(len(rows) - bar.n)

  rows = profiles.run(centre, axes, pts, score, a.population, a.generations, a.seed, a.sigma, done, save)
  bar.close()
  t_search = before + time.time() - t0  # over every run of these profiles
  best = profiles.bests(rows, len(pts))
  slice_rows = sorted((r for r in rows if r["gen"] == -1), key=lambda r: r["point"])
  # the second score, phases shifted: each point's best and each slice point (the noise's pairs)
  again = list(best) + [r for r in slice_rows if r is not best[r["point"]]]
  loss2, _ = calibration.scorer_fn(
    calibration.shifted(proto, SHIFT), base, a.chunk, name, sp.search["scorer"], spent=spent
  )([r["values"] for r in again])
  key = lambda r: (r["point"], r["gen"], r["index"])
  second = {key(r): float(x) for r, x in zip(again, loss2)}
  pairs = [(r["fitness"], second[key(r)]) for r in slice_rows]
  pairs = [q for q in pairs if max(q) < calibration.NO_GAIT]
  noise = profiles.noise(pairs)
  table = []
  for p, (ax, v) in enumerate(pts):
    b, s = best[p], slice_rows[p]
    table.append(dict(
      axis=ax, value=v, loss=second[key(b)], search_loss=b["fitness"], slice_loss=s["fitness"],
      slice_again=second[key(s)], best_gen=b["gen"], best_values=b["values"],
    ))  # fmt: skip
  doc = dict(
    identity=ident,
    config=a.config,
    model=name,
    shift_rad=SHIFT,
    points=table,
    noise=dict(sd=noise, pairs=len(pairs)),
    verdicts=profiles.verdicts(table, noise, names, pool=profiles.differences(table)),
    trade=profiles.trade(best, axes),
    cost=dict(
      device=host.device_name(),
      search_s=t_search,
      total_s=before + time.time() - t0,
      candidates=len(rows) + len(again),
      scorer=sp.search["scorer"],
      steps_this_run=spent,
    ),  # fmt: skip
  )
  files.write_json(os.path.join(a.out, "profile.json"), doc)
  _write_csv(os.path.join(a.out, "profile.csv"), table)
  plot.profiles(doc, axes, os.path.join(a.out, "profile.png"))
  _say(doc)
  print(f"-> {a.out}")
  return 0


def _write_csv(path, table):
  keys = ["axis", "value", "loss", "search_loss", "slice_loss", "slice_again", "best_gen"]
  cell = lambda x: f"{x:.6g}" if isinstance(x, float) else str(x)
  lines = [",".join(keys)] + [",".join(cell(r[k]) for k in keys) for r in table]
  files.write_text(path, "\n".join(lines) + "\n")
