"""The commands over many cases: sweep, study, ground-sweep, figure, compare, bench, scaling."""

import math
import os
import sys
import time

import mjxwalk.cli.calibrate as calibrate
import mjxwalk.cli.limit_cycle as limit_cycle
import mjxwalk.cli.redraw as redraw
import mjxwalk.cli.runtime as runtime
from mjxwalk.base import files, host
from mjxwalk.cli.args import axis_override, protocol_override, value_range
from mjxwalk.results.cases import case_count


def _load(a):
  """The config of a sweep or study command with its --preset, --protocol and --axis settings."""
  from mjxwalk.base import spec

  protocol, axes = dict(protocol_override(t) for t in a.protocol), dict(axis_override(t) for t in a.axis)
  return spec.load(a.config, protocol, preset=a.preset, axes=axes)


def cmd_sweep(a):
  from mjxwalk.base import spec
  from mjxwalk.engine import sweep

  if a.num_processes < 1:
    raise sweep.SweepError(f"--num-processes must be at least 1, got {a.num_processes}")
  if not 0 <= a.process_id < a.num_processes:
    raise sweep.SweepError(
      f"--process-id {a.process_id} is not allowed: 0..{a.num_processes - 1} for --num-processes {a.num_processes}"
    )
  sp = _load(a)
  if a.coordinator:  # one process per host, each taking its share of the cases
    import jax

    jax.distributed.initialize(a.coordinator, num_processes=a.num_processes, process_id=a.process_id)
  share = f" (share {a.process_id} of {a.num_processes})" if a.num_processes > 1 else ""
  print(f"mjxwalk sweep {sp.name}: {case_count(sp):,} cases{share} on {host.device_name()} -> {a.out}")
  man = sweep.run(
    sp,
    a.out,
    resume=a.resume,
    weights=a.weights,
    progress=not a.quiet,
    model=spec.robot_file(a.model) if a.model else "",
    process=(a.process_id, a.num_processes),
    traces=runtime.trace_folder(),
    force=a.force,
  )
  if man["status"] == "share_done":
    print(f"process {a.process_id}: its {man['share']} cases are in {a.out}/chunks; process 0 writes the results")
    return 0
  if man["status"] != "done":
    print(f"sweep {man['status']}: rerun with --resume to continue", file=sys.stderr)
    return 1
  with open(os.path.join(a.out, "summary.md")) as f:
    print(f.read())
  return 0


def cmd_study(a):
  from mjxwalk.base import spec
  from mjxwalk.engine import study

  sp = _load(a)
  if not sp.params:
    raise spec.SpecError(f"{a.config}: a study needs a [params] grid (e.g. K0, alpha, anneal, omega0)")
  n_g = sp.gait_count()
  print(
    f"mjxwalk study {sp.name}: {n_g} grid points x {case_count(sp) // n_g} push cases "
    f"on {host.device_name()} -> {a.out}"
  )
  model = spec.robot_file(a.model) if a.model else ""
  doc = study.run(sp, a.out, resume=a.resume, weights=a.weights, progress=not a.quiet, model=model, force=a.force)
  if doc["status"] != "done":
    print(f"study {doc['status']}: rerun with --resume to continue", file=sys.stderr)
    return 1
  rows = study.read_rows(os.path.join(a.out, "study.csv"))
  names = sorted(sp.params)
  print(
    f"  {'condition':10s}"
    + "".join(f"{n:>8s}" for n in names)
    + f"{'steady':>8s}{'period':>8s}{'speed':>8s}{'w_hat':>8s}{'conv':>6s}{'fwd N':>8s}{'bwd N':>8s}"
  )
  for r in rows:
    print(
      f"  {r['condition']:10s}"
      + "".join(f"{r[n]:8.3g}" for n in names)
      + f"{str(r['steady']):>8s}{r['period_s']:8.3f}{r['speed_mps']:8.3f}{r['omega_hat']:8.3f}"
      f"{r['steps_to_converge']:6.0f}{r['mean_forward_N']:8.2f}{r['mean_backward_N']:8.2f}"
    )
  if not a.no_figures:
    _study_figures(a.out, rows)
  print(f"  {doc['timings']['total_s']:.0f} s; wrote {a.out}/study.csv, study.json")
  return 0


def _study_figures(out, rows):
  from mjxwalk import plots

  plots.study_heatmaps(rows, os.path.join(out, "study_heatmaps.png"))
  plots.period_vs_alpha(rows, os.path.join(out, "period_vs_alpha.png"))
  print(f"wrote {out}/study_heatmaps.png, period_vs_alpha.png (+ .pdf)")


def cmd_ground_sweep(a):
  import numpy as np

  from mjxwalk import plots
  from mjxwalk.engine import ground_sweep
  from mjxwalk.robot import ground

  try:
    f_lo, f_hi = value_range("--friction", a.friction, 0.01, 5.0)
    s_lo, s_hi = value_range("--slope-deg", a.slope_deg, -15.0, 15.0)
  except ValueError as e:
    print(f"mjxwalk ground-sweep: error: {e}", file=sys.stderr)
    return 2
  if os.path.exists(os.path.join(a.out, "ground_sweep.json")):
    print(f"mjxwalk ground-sweep: error: {a.out} already holds a ground sweep; choose another --out", file=sys.stderr)
    return 2
  rng = np.random.default_rng(a.seed)
  fr = rng.uniform(f_lo, f_hi, a.samples)
  sl = rng.uniform(s_lo, s_hi, a.samples)
  if a.samples < 1 or a.chunk < 1:
    print(f"mjxwalk ground-sweep: error: --samples {a.samples} and --chunk {a.chunk} must be >= 1", file=sys.stderr)
    return 2
  print(
    f"mjxwalk ground-sweep: {a.samples} grounds (friction {f_lo:g}-{f_hi:g}, slope {s_lo:+g}..{s_hi:+g} deg) "
    f"x reset/no_reset, {a.seconds:g} s each, on {host.device_name()}"
  )
  t0 = time.perf_counter()
  r = ground_sweep.survival(fr, sl, a.seconds, chunk=a.chunk)
  wall = time.perf_counter() - t0
  os.makedirs(a.out, exist_ok=True)
  ground_sweep.write_survival_csv(os.path.join(a.out, "ground_sweep.csv"), r)
  surv = {c: float(1.0 - r["fell"][ci].mean()) for ci, c in enumerate(r["conditions"])}
  doc = dict(
    samples=a.samples,
    seed=a.seed,
    seconds=a.seconds,
    friction=[f_lo, f_hi],
    slope_deg=[s_lo, s_hi],
    survival=surv,
    wall_s=wall,
    device=host.device_name(),
    friction_assumed=ground.FRICTION,
  )
  files.write_json(os.path.join(a.out, "ground_sweep.json"), doc)
  for c, v in surv.items():
    print(f"  {c:9s} survival {100 * v:5.1f} % of {a.samples}")
  print(f"  {wall:.0f} s; wrote {a.out}/ground_sweep.csv, ground_sweep.json")
  if not a.no_figures:
    plots.ground_sweep_figure(os.path.join(a.out, "ground_sweep.csv"), os.path.join(a.out, "ground_sweep.png"))
    print(f"wrote {a.out}/ground_sweep.png (+ .pdf)")
  return 0


def cmd_figure(a):
  from mjxwalk import plots
  from mjxwalk.results import store

  if a.kind == "means":
    return _means_figure(a)
  if len(a.dir) > 1:
    print(f"mjxwalk figure: error: figure {a.kind} takes one folder, got {len(a.dir)}", file=sys.stderr)
    return 2
  a.dir = a.dir[0]

  if a.kind == "hwlog":
    if not os.path.isfile(a.dir):
      print(f"mjxwalk figure: error: {a.dir} is not a hardware log (mjxwalk hw --log FILE)", file=sys.stderr)
      return 2
    out = a.out or os.path.splitext(a.dir)[0] + ".png"
    plots.hw_figure(a.dir, out)
    print(f"wrote {out} (+ .pdf)")
    return 0
  if not os.path.isdir(a.dir):
    print(f"mjxwalk figure: error: {a.dir} is not a results folder", file=sys.stderr)
    return 2
  if a.kind == "limit-cycle":
    return limit_cycle.draw(a.dir, tuple(limit_cycle.FIGURES))
  if a.kind in redraw.REDRAWN:
    return redraw.redraw(a)
  if a.kind == "calibration":
    return calibrate.draw(a.dir, a.out)
  if a.kind == "study":
    from mjxwalk.engine import study

    if not os.path.exists(os.path.join(a.dir, "study.csv")):
      print(f"mjxwalk figure: error: {a.dir} has no study.csv (run `mjxwalk study` to the end first)", file=sys.stderr)
      return 2
    _study_figures(a.dir, study.read_rows(os.path.join(a.dir, "study.csv")))
    return 0
  from_tolerance = a.kind in ("fig3", "durations")
  need = "tolerance.csv" if from_tolerance else "results.csv"
  if not (os.path.exists(os.path.join(a.dir, need)) if from_tolerance else store.results_path(a.dir)):
    print(f"mjxwalk figure: error: {a.dir} has no {need} (run `mjxwalk sweep` to the end first)", file=sys.stderr)
    return 2
  out = a.out or os.path.join(a.dir, f"{a.kind}.png")
  {"fig3": plots.fig3, "map": plots.survival_map, "impulse": plots.impulse_map, "durations": plots.durations_map}[
    a.kind
  ](a.dir, out)
  print(f"wrote {out} (+ .pdf)")
  return 0


def _means_figure(a) -> int:
  """`mjxwalk figure means DIR [DIR ...] [--centre DIR]`: the mean tolerated pushes against each
  sweep's one swept parameter, a column each (--centre: a sweep of the robot itself, drawn at its
  value of each parameter); the numbers drawn in means.csv beside the PNG."""
  import json

  from mjxwalk import plots
  from mjxwalk.engine import study
  from mjxwalk.plots.studies import swept_parameter

  def groups_of(folder, one=True):
    path = os.path.join(folder, "summary.json")
    with open(path, encoding="utf-8") as f:
      groups = json.load(f)["groups"]
    if one:
      swept_parameter(groups)
    return groups

  try:
    sweeps = [groups_of(folder) for folder in a.dir]
    if a.centre:
      centre, values = groups_of(a.centre, one=False), _robot_values(a.centre)
      if len({json.dumps(g["params"], sort_keys=True) for g in centre}) > 1:
        raise ValueError(f"--centre {a.centre} sweeps a parameter; it must be a sweep of the robot alone")
      for groups in sweeps:
        name = swept_parameter(groups)
        if name in values and not any(math.isclose(values[name], g["params"][name], rel_tol=1e-6) for g in groups):
          groups += [dict(g, params={**groups[0]["params"], name: values[name]}) for g in centre]
    out = a.out or os.path.join(a.dir[0], "means.png")
    plots.means_vs_param(sweeps, out)
  except (OSError, ValueError, KeyError, TypeError, AttributeError, UnicodeDecodeError) as e:
    print(f"mjxwalk figure: error: {str(e)[:300]}", file=sys.stderr)
    return 2
  nan = lambda v: float("nan") if v is None else v  # no gait: an empty cell
  rows = [
    dict(
      parameter=n,
      value=g["params"][n],
      condition=g["condition"],
      direction=g["direction"],
      mean_tolerated_N=nan(g["mean_tolerated_N"]),
    )
    for groups in sweeps
    for n in [swept_parameter(groups)]
    for g in sorted(groups, key=lambda g: g["params"][n])
  ]
  study.write_rows(os.path.splitext(out)[0] + ".csv", rows)
  print(f"wrote {out} (+ .pdf, .csv)")
  return 0


def _robot_values(folder) -> dict:
  """The parameter values of the robot a sweep folder walked (its MJCF's model values and carried
  controller values, the controller's defaults, and the sweep's own one-valued axes)."""
  import json

  from mjxwalk.core import biped
  from mjxwalk.robot import variants
  from mjxwalk.search import calibration

  with open(os.path.join(folder, "manifest.json"), encoding="utf-8") as f:
    sp = json.load(f)["spec"]
  name = sp.get("model_file") or biped.DEFAULT_MODEL
  values = {**variants.shipped(name), **calibration.controller_defaults()}
  values.update(biped.controller_values(biped.load_model(name), name))
  values.update({k: v[0] for k, v in {**sp.get("params", {}), **sp.get("model", {})}.items() if len(v) == 1})
  return values


def cmd_compare(a):
  from mjxwalk.results import analysis, store

  loaded = []
  for d in (a.a, a.b, *a.rounding):
    res = store.results_path(d)
    for need, have in (("results.csv", res), ("tolerance.csv", os.path.isfile(os.path.join(d, "tolerance.csv")))):
      if not have:
        print(
          f"mjxwalk compare: error: {d} has no {need} (a finished `mjxwalk sweep` folder is needed)", file=sys.stderr
        )
        return 2
    loaded.append((store.read_results_csv(res), analysis.read_tolerance(d)))
  try:
    doc = analysis.compare(loaded[0][0], loaded[1][0], loaded[0][1], loaded[1][1], [r for r, _ in loaded[2:]])
  except analysis.CompareError as e:
    print(f"mjxwalk compare: error: {e}", file=sys.stderr)
    return 2
  doc.update(a=a.a, b=a.b, **(dict(rounding=a.rounding) if a.rounding else {}))
  print(
    f"mjxwalk compare {a.a} vs {a.b}: {doc['cases_run_in_both']} cases run in both, "
    f"{100 * doc['same_outcome']:.2f} % same outcome ({doc['cases_differing']} differ)"
  )
  for g, e in doc["groups"].items():
    print(f"  {g:20s} {100 * e['same_outcome']:6.2f} % of {e['cases']}")
  if doc["curves"]:
    print(
      f"  tolerance curves: {doc['curves_within_one_step']} of {doc['curves']} within one force step; "
      f"largest gap {doc['curve_max_gap_N']:.2f} N, mean {doc['curve_mean_gap_N']:.3f} N"
    )
  pct = lambda x: "no case" if x is None else f"{100 * x:.2f} %"
  bb = doc["boundary_band"]
  if bb["width_median_N"] is not None:
    print(
      f"  {a.a}'s boundary bands (below: every case tolerated, above: every case fell; width median "
      f"{bb['width_median_N']:.2f} N, largest {bb['width_max_N']:.2f} N) hold {bb['cases_inside']} cases"
    )
  for o in bb["outside"]:
    where = "outside them" if o["margin_steps"] == 0 else f"{o['margin_steps']} force step(s) further out"
    print(f"    {where}: {pct(o['same_outcome'])} same outcome ({o['cases_differing']} of {o['cases']} differ)")
  for d, f in zip(a.rounding, doc.get("rounding_floor", ())):
    print(f"  rounding floor: {a.a} vs {d}: {pct(f['same_outcome'])} same outcome ({f['cases_differing']} differ)")
  if a.rounding:
    print(
      f"  outside the {doc['rounding_sensitive']} rounding-sensitive cases: {pct(doc['same_outcome_robust'])} "
      f"same outcome ({doc['cases_differing_robust']} of {doc['cases_robust']} differ)"
    )
  if a.json:
    files.write_json(a.json, doc)
  if a.plot:
    from mjxwalk import plots

    names = tuple(os.path.basename(os.path.normpath(d)) for d in (a.a, a.b))
    plots.compare_map(loaded[0][0], loaded[1][0], a.plot, names if names[0] != names[1] else ("a", "b"))
    print(f"wrote {a.plot} (+ .pdf)")
  return 0


def cmd_bench(a):
  from mjxwalk.core import physics
  from mjxwalk.perf import bench

  batches = [int(x) for x in a.batches.split(",")]
  try:
    opts = bench.parse_variant(a.solver)
    variants = [bench.parse_variant(v) for v in a.variants.split(";") if v.strip()]
  except ValueError as e:
    print(f"mjxwalk bench: error: {e}", file=sys.stderr)
    return 2
  emit = (lambda doc: files.write_json(a.json, doc)) if a.json else None  # after every measurement
  doc = bench.run(
    batches,
    a.window_steps,
    a.windows,
    a.baseline_seconds,
    a.procs,
    opts,
    variants,
    a.variant_batch,
    emit,
    a.linalg,
    a.kernel_opt_level,
    physics.Loops(a.solver_loop, a.line_search),
  )
  if a.plot:
    bench.plot(doc, a.plot)
  return 0


def cmd_scaling(a):
  from mjxwalk.base import spec
  from mjxwalk.perf import scaling

  spec.load(a.config)  # a bad config is named here, before any sweep starts
  try:
    counts = [int(x) for x in a.devices.split(",")]
  except ValueError:
    counts = []
  if not counts or min(counts) < 1:
    print(
      f"mjxwalk scaling: error: --devices {a.devices!r} must be a comma-separated list of counts >= 1", file=sys.stderr
    )
    return 2
  have = 0 if a.cpu else scaling.gpu_count()
  if have and max(counts) > have:
    print(f"mjxwalk scaling: error: --devices asks for {max(counts)} GPUs; this host has {have}", file=sys.stderr)
    return 2
  print(f"mjxwalk scaling {a.config}: {counts} {'GPUs' if have else 'forced CPU devices'} -> {a.out}")
  doc = scaling.run(a.config, counts, a.out, gpus=bool(have), protocol=a.protocol)
  if a.json:
    files.write_json(a.json, doc)
  if a.plot:
    scaling.plot(doc, a.plot)
  return 0
