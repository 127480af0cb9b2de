"""The limit-cycle commands: stability (multipliers), prc (phase response curves and the gait
sensitivity norm), basins, design-reset (a searched phase-resetting curve) and stability-map."""

import dataclasses
import functools
import os
import time

import numpy as np

from mjxwalk.base import files
from mjxwalk.base.spec import robot_file
from mjxwalk.cli.args import count, number_list, positive_float

# design-reset's reduced Fig. 3 forces, N, sized for the default robot (its tolerances lie at 0.5-10 N)
DESIGN_FORWARD = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0)
DESIGN_BACKWARD = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0)
CONDITIONS = {"both": ("reset", "no_reset"), "reset": ("reset",), "no_reset": ("no_reset",)}


def _jsonable(x):
  """numpy arrays and scalars as lists and floats (NaN kept as null-free floats: JSON NaN)."""
  if isinstance(x, dict):
    return {k: _jsonable(v) for k, v in x.items()}
  if isinstance(x, (list, tuple)):
    return [_jsonable(v) for v in x]
  if isinstance(x, (np.ndarray, np.floating, np.integer, np.bool_)):
    return _jsonable(x.tolist()) if isinstance(x, np.ndarray) else x.item()
  return x


def _header(t0):
  from mjxwalk.base import host

  return dict(device=host.device_name(), versions=host.versions(), commit=host.git_revision(), seconds=time.time() - t0)


def _write(out, name, doc):
  os.makedirs(out, exist_ok=True)
  path = os.path.join(out, name)
  files.write_json(path, _jsonable(doc))
  print(f"wrote {path}")


# What `draw` redraws: the kind, the results file it reads and the figures it writes.
FIGURES = {
  "stability": ("stability.json", ("multipliers",)),
  "midswing": ("stability_midswing.json", ("midswing",)),
  "prc": ("prc.json", ("prc", "gsn")),
  "basins": ("basins.json", ("basins",)),
  "design": ("design.json", ("design",)),
  "map": ("stability_map.json", ("stability_map",)),
}


def draw(folder, kinds) -> int:
  """Draws the figures of each kind in `kinds` (FIGURES) from its results file in folder; a kind
  whose file is missing is skipped when several are asked for, an error (2) when one is."""
  import json

  from mjxwalk.plots import stability as figs

  drawn = 0
  for kind in kinds:
    name, outs = FIGURES[kind]
    path = os.path.join(folder, name)
    if not os.path.exists(path):
      if len(kinds) == 1:
        print(f"mjxwalk figure: error: {folder} has no {name}", file=os.sys.stderr)
        return 2
      continue
    with open(path, encoding="utf-8") as f:
      doc = json.load(f)
    res = {c: doc[c] for c in CONDITIONS["both"] if c in doc}
    png = lambda n: os.path.join(folder, f"{n}.png")
    if kind == "stability":
      figs.multipliers_figure(res, png("multipliers"))
    elif kind == "midswing":
      figs.midswing_figure(res, png("midswing"))
    elif kind == "prc":
      figs.prc_figure(res, png("prc"))
      figs.gsn_figure(res, png("gsn"))
    elif kind == "basins":
      figs.basins_figure(res, png("basins"))
    elif kind == "design":
      figs.design_figure(read_rows(os.path.join(folder, "candidates.csv")), doc, png("design"))
    else:
      figs.radius_map_figure(doc["rows"], png("stability_map"))
    print("wrote " + ", ".join(png(n) for n in outs) + " (+ .pdf)")
    drawn += 1
  if not drawn:
    print(
      f"mjxwalk figure: error: {folder} has none of " + ", ".join(v[0] for v in FIGURES.values()), file=os.sys.stderr
    )
    return 2
  return 0


def _each_condition(a, analyse, report, name: str) -> int:
  """analyse(reset=..., **--param) for each of --condition's conditions, a line of report(result)
  each; the results (and where they ran) written to OUT/name after each condition, before its
  line (so that a later failure loses nothing done), and their figures drawn."""
  from mjxwalk.engine import sweep

  t0 = time.time()
  res = {}
  for cond in CONDITIONS[a.condition]:
    res[cond] = r = analyse(reset=cond == "reset", model=robot_file(a.model), **dict(a.param))
    _write(a.out, name, dict(res, robot=sweep.robot_identity(robot_file(a.model)), **_header(t0)))
    print(f"{cond}: {report(r)}" if r["steady"] else f"{cond}: no steady gait (the robot fell while settling)")
  return draw(a.out, (next(k for k, v in FIGURES.items() if v[0] == name),))


def cmd_stability(a):
  from mjxwalk.cycle import midswing, stability
  from mjxwalk.engine import guards

  if len(a.decay_forces) != len(stability.DECAY_PUSHES):  # a usage error: before anything runs
    n = len(stability.DECAY_PUSHES)
    print(f"mjxwalk stability: error: --decay-forces takes {n} forces, got {a.decay_forces}", file=os.sys.stderr)
    return 2

  # two conditions: +- pairs per size, and the decay's starts, which run in one vmap keeping each stride's state
  # and the amplitude ladder's starts and their pairs, and each further settle's fit
  a.sigmas = a.sigmas or (stability.SIGMAS if a.section == "strike" else midswing.SIGMAS)
  a.amplitudes = tuple(a.amplitudes or stability.AMPLITUDES)
  rollouts = 2 * (2 * a.pairs * len(a.sigmas) + 2 * a.repeats + 6 * a.repeats + 2 * a.pairs * (a.settles - 1))
  big = max((("--pairs", a.pairs), ("--repeats", a.repeats), ("--sigmas", len(a.sigmas))), key=lambda kv: kv[1])
  guards.run("stability", rollouts, 2, 1, 2 * a.repeats * a.strides, big, force=a.force, batched=False)

  if a.section == "midswing":
    return _midswing(a)
  if a.timestep:
    print("mjxwalk stability: error: --timestep: only with --section midswing", file=os.sys.stderr)
    return 2

  def report(r):
    jf = r.get("jacfwd", {}).get("spectral_radius_off_orbit", float("nan"))
    return (
      f"spectral radius {r['spectral_radius']:.3f} (difference size {r['difference_size']:g}), measured decay "
      f"{r['measured_decay_per_stride']:.3f} per stride, jacfwd {jf:.3f}; stride {r['stride_s']:.3f} s"
    )

  run = functools.partial(
    stability.analyse,
    decay_pushes=tuple((float(f), o) for f, (_, o) in zip(a.decay_forces, stability.DECAY_PUSHES)),
    settle_s=a.settle,
    pairs=a.pairs,
    repeats=a.repeats,
    strides=a.strides,
    seed=a.seed,
    jacfwd=not a.no_jacfwd,
    subspace=a.subspace,
    sigmas=tuple(a.sigmas),
    settles=a.settles,
    amplitudes=a.amplitudes,
  )
  return _each_condition(a, run, report, "stability.json")


def _midswing(a):
  """`stability --section midswing`: the return map on the mid-stance section (midswing.py)."""
  from mjxwalk.cycle import midswing

  def report(r):
    sm = r["smoothness"]
    ratio = sm["second_difference"] / sm["first_difference"] if sm["first_difference"] else float("nan")
    return (
      f"spectral radius {r['spectral_radius']:.3f} at difference size {r['difference_size']:g}, R^2 "
      f"{r['r2_overall']:.2f}; zero-amplitude decay {r['zero_amplitude_decay']:.3f}; second / first differences "
      f"along a scan {ratio:.1f}"
    )

  sigmas = tuple(a.sigmas)
  run = functools.partial(
    midswing.analyse, settle_s=a.settle, pairs=a.pairs, repeats=a.repeats, strides=a.strides, seed=a.seed,
    sigmas=sigmas, settles=a.settles, timestep=a.timestep, amplitudes=a.amplitudes, subspace=a.subspace,
  )  # fmt: skip
  return _each_condition(a, run, report, "stability_midswing.json")


def cmd_prc(a):
  from mjxwalk.cycle import phase_response
  from mjxwalk.engine import guards

  big = max((("--phases", a.phases), ("--forces", len(a.forces))), key=lambda kv: kv[1])
  guards.run("prc", a.phases * len(a.forces) * 2, 2, a.phases, a.chunk, big, force=a.force)

  run = functools.partial(
    phase_response.prc,
    phases=tuple(np.arange(a.phases) * (2 * np.pi / a.phases)),
    forces=tuple(a.forces),
    duration_s=a.duration,
    settle_s=a.settle,
    after_s=a.after,
    chunk=a.chunk,
  )
  report = lambda r: (
    f"max |shift| {np.nanmax(np.abs(r['shift_rad'])):.3f} rad; median GSN {np.nanmedian(r['gsn']):.2f} / (N s)"
    f" against the steady gait, {np.nanmedian(r['gsn_paired']):.2f} against the paired unpushed runs"
  )
  return _each_condition(a, run, report, "prc.json")


def cmd_basins(a):
  from mjxwalk.cycle import phase_response
  from mjxwalk.engine import guards

  guards.run("basins", 2 * a.n * a.n, 2, 1, a.chunk, ("--n", a.n), force=a.force)

  run = functools.partial(
    phase_response.basins,
    axes=tuple(a.axes),
    spans=tuple(a.spans),
    n=a.n,
    seconds=a.seconds,
    settle_s=a.settle,
    chunk=a.chunk,
  )
  report = lambda r: f"{np.mean(r['survived']):.0%} of {a.n}x{a.n} starts walk on for {a.seconds:g} s"
  return _each_condition(a, run, report, "basins.json")


def _rows_csv(path, rows):
  from mjxwalk.base import files
  from mjxwalk.core import cpg

  genes = ["prc_gain"] + [f"prc_c{k}" for k in range(cpg.PRC_KNOTS)]
  lines = [",".join(["gen", "index", *genes, "mean_forward_N", "mean_backward_N", "score"])]
  for r in sorted(rows, key=lambda r: (r["gen"], r["index"])):
    vals = [r["gen"], r["index"], *r["genes"], r["mean_forward_N"], r["mean_backward_N"], r["score"]]
    lines.append(",".join(repr(float(v)) if isinstance(v, float) else str(v) for v in vals))
  files.write_text(path, "\n".join(lines) + "\n")


def read_rows(path):
  """The rows of a candidates.csv (for a resumed search); raises ValueError naming the line."""
  return [
    dict(gen=int(v[0]), index=int(v[1]), genes=v[2:-3], mean_forward_N=v[-3], mean_backward_N=v[-2], score=v[-1])
    for v in files.read_numbers(path)[1]
  ]


def add_design_reset(sub):
  """The `design-reset` subcommand on the parser's subparsers."""
  s = sub.add_parser("design-reset", help="search a phase-resetting curve g (CMA-ES) for the largest Fig. 3 robustness")
  s.add_argument("--out", required=True, metavar="DIR")
  s.add_argument("--generations", type=count("--generations", 1, 10000), default=8)
  s.add_argument("--population", type=count("--population", 4, 4096), default=8)
  s.add_argument("--sigma", type=positive_float("--sigma"), default=0.3, help="CMA-ES's initial step size, rad")
  s.add_argument("--seed", type=count("--seed", 0), default=0)
  s.add_argument("--phases", type=count("--phases", 1, 720), default=8, help="push phases per candidate")
  s.add_argument("--settle", type=positive_float("--settle"), default=10.0, help="s of walking before the pushes")
  s.add_argument("--after", type=positive_float("--after"), default=6.0, help="s a pushed case must walk on")
  s.add_argument("--chunk", type=count("--chunk"), default=256, help="rollouts per batch")
  s.add_argument(
    "--forward",
    type=number_list("--forward", positive=True),
    default=list(DESIGN_FORWARD),
    help="ascending forward forces, N (default: sized for the default robot)",
  )
  s.add_argument(
    "--backward",
    type=number_list("--backward", positive=True),
    default=list(DESIGN_BACKWARD),
    help="ascending backward force magnitudes, N",
  )
  s.add_argument("--resume", action="store_true", help="continue the search in DIR from its candidates.csv")
  s.add_argument("--quiet", action="store_true", help="no progress bar")
  s.add_argument("--force", action="store_true", help="run even past the size guard (docs/config.md)")
  s.set_defaults(fn=cmd_design_reset)


def cmd_design_reset(a):
  from tqdm import tqdm

  from mjxwalk.cycle import reset_design
  from mjxwalk.engine import guards

  n_f, big = (
    len(a.forward) + len(a.backward),
    max((("--population", a.population), ("--phases", a.phases)), key=lambda kv: kv[1]),
  )
  guards.run("design-reset", a.population * a.phases * n_f, a.population, a.phases, a.chunk, big, force=a.force)
  t0 = time.time()
  os.makedirs(a.out, exist_ok=True)
  table = os.path.join(a.out, "candidates.csv")
  done = []
  if a.resume and os.path.exists(table):
    try:
      done = read_rows(table)
    except (ValueError, UnicodeDecodeError) as e:
      print(f"mjxwalk design-reset: error: cannot resume from {table}: {e}", file=os.sys.stderr)
      return 2
  for name, forces in (("--forward", a.forward), ("--backward", a.backward)):
    if list(forces) != sorted(set(forces)):
      print(f"mjxwalk design-reset: error: {name} {forces} must be ascending and distinct", file=os.sys.stderr)
      return 2
  proto = reset_design.Protocol(
    phases=tuple(np.arange(a.phases) * (2 * np.pi / a.phases) + 0.2),
    settle_s=a.settle,
    after_s=a.after,
    forward=tuple(a.forward),
    backward=tuple(a.backward),
  )
  bar = tqdm(total=a.generations, desc="design-reset", unit="gen", disable=a.quiet)
  bar.update(len({r["gen"] for r in done}))

  def save(rows):
    _rows_csv(table, rows)
    best = max(rows, key=lambda r: r["score"])
    bar.set_postfix(best=f"{best['score']:.3f}")
    bar.update(1)

  rows = reset_design.search(a.generations, a.population, proto, a.seed, a.sigma, done, save, a.chunk)
  bar.close()
  best = max(rows, key=lambda r: r["score"])
  names = ("designed", "paper_reset", "no_reset")
  genes = np.stack([best["genes"], reset_design.PAPER_GENES, reset_design.NO_RESET_GENES])
  searched = reset_design.evaluate(genes, proto, a.chunk)
  check = reset_design.evaluate(genes, reset_design.held_out(proto), a.chunk)
  doc = dict(
    best=dict(best, params=reset_design.curve_params(best["genes"])),
    protocol=dataclasses.asdict(proto),
    held_out_protocol={k: getattr(reset_design.held_out(proto), k) for k in ("phases", "forward", "backward")},
    generations=a.generations,
    population=a.population,
    seed=a.seed,
    sigma0=a.sigma,
    candidates=len(rows),
    searched={
      n: {k: searched[k][i] for k in ("mean_forward", "mean_backward", "score", "forward", "backward")}
      for i, n in enumerate(names)
    },
    held_out={
      n: {k: check[k][i] for k in ("mean_forward", "mean_backward", "score", "forward", "backward")}
      for i, n in enumerate(names)
    },
  )
  _write(a.out, "design.json", dict(doc, **_header(t0)))
  draw(a.out, ("design",))
  for n in names:
    s, c = doc["searched"][n], doc["held_out"][n]
    print(
      f"{n}: searched {s['mean_forward']:+.2f} / -{s['mean_backward']:.2f} N, "
      f"held out {c['mean_forward']:+.2f} / -{c['mean_backward']:.2f} N"
    )
  return 0


def cmd_stability_map(a):
  import csv

  from mjxwalk.base import files
  from mjxwalk.cycle import stability
  from mjxwalk.cycle.gsn_map import spearman

  t0 = time.time()
  study = []
  if a.study:
    path = os.path.join(a.study, "study.csv")
    with open(path, encoding="utf-8") as f:
      for r in csv.DictReader(f):
        if r.get("condition") == "reset" and float(r.get("anneal", 1.0)) == a.anneal:
          study.append(dict(r, K0=float(r["K0"]), alpha=float(r["alpha"])))
  rows = stability.radius_map(
    a.K0,
    a.alpha,
    a.anneal,
    settle_s=a.settle,
    pairs=a.pairs,
    repeats=a.repeats,
    strides=a.strides,
    sigmas=tuple(a.sigmas),
  )
  for r in rows:
    s = next((x for x in study if x["K0"] == r["K0"] and x["alpha"] == r["alpha"]), {})
    for key in ("mean_forward_N", "mean_backward_N"):
      r[key] = float(s[key]) if s.get(key) not in (None, "") else float("nan")
    print(
      f"K0={r['K0']:g} alpha={r['alpha']:g}: radius {r['spectral_radius']:.3f}, "
      f"decay {r['measured_decay_per_stride']:.3f}"
    )
  corr = {
    k: spearman([r["spectral_radius"] for r in rows], [abs(r[k]) for r in rows], min_pairs=3)
    for k in ("mean_forward_N", "mean_backward_N")
  }
  os.makedirs(a.out, exist_ok=True)
  keys = list(rows[0])
  files.write_text(
    os.path.join(a.out, "stability_map.csv"),
    "\n".join([",".join(keys)] + [",".join(str(r[k]) for k in keys) for r in rows]) + "\n",
  )
  _write(a.out, "stability_map.json", dict(rows=rows, spearman_radius_vs_tolerance=corr, study=a.study, **_header(t0)))
  draw(a.out, ("map",))
  print(
    "Spearman rank correlation, radius vs tolerance: "
    f"forward {corr['mean_forward_N']:+.2f}, backward {corr['mean_backward_N']:+.2f}"
  )
  return 0
