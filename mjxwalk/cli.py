"""The `mjxwalk` command line (a shell over the pure core)."""

import argparse
import atexit
import math
import os
import sys
import threading

from mjxwalk.analysis import write_json
from mjxwalk.spec import LINALG as LINALG_CHOICES, LOOP as LOOP_CHOICES


def positive_float(name):
  """argparse type: a finite number > 0, the error naming the option."""
  def parse(text):
    try:
      v = float(text)
    except ValueError:
      raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
    if not (math.isfinite(v) and v > 0):
      raise argparse.ArgumentTypeError(f"{name} must be a finite number > 0, got {text!r}")
    return v
  return parse


def finite_float(name):
  """argparse type: a finite number, the error naming the option."""
  def parse(text):
    try:
      v = float(text)
    except ValueError:
      raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
    if not math.isfinite(v):
      raise argparse.ArgumentTypeError(f"{name} must be finite, got {text!r}")
    return v
  return parse


def _print_walk(label, res, a):
  from mjxwalk import walk
  print(f"mjxwalk walk: {a.seconds:g} s, generator {a.generator}, ground {a.ground}"
        + (f" {a.slope_deg:+g} deg" if a.ground == "slope" else "") + f", {label}")
  print(f"  {'':24s}{'mjxwalk':>10s}{'paper':>10s}")
  print(f"  {'steps':24s}{res.steps:>10d}{'':>10s}")
  print(f"  {'fell':24s}{str(res.fell) + (f' @ {res.fall_time:.2f}s ({res.fall_cause})' if res.fell else ''):>10s}")
  print(f"  {'steady step period [s]':24s}{res.period_s:>10.3f}{walk.PAPER['period_s']:>10.2f}")
  print(f"  {'speed [m/s]':24s}{res.speed_mps:>10.3f}{walk.PAPER['speed_mps']:>10.2f}")
  print(f"  {'adapted omega_hat [rad/s]':24s}{res.omega_hat:>10.3f}{'':>10s}")


def cmd_walk(a):
  from mjxwalk import ground, plots, walk
  try:
    m = ground.load(a.ground, a.slope_deg)
  except ground.GroundError as e:
    print(f"mjxwalk walk: error: {e}", file=sys.stderr)
    return 2
  base = {}
  if a.reset_off_at is not None:
    base["reset_until"] = a.reset_off_at
  if a.both:
    runs = [("with reset", dict(base, reset=1.0)), ("no reset", dict(base, reset=0.0))]
  else:
    cond = "no reset" if a.no_reset else ("reset off at %.1f s" % a.reset_off_at if a.reset_off_at else "with reset")
    runs = [(cond, dict(base, reset=0.0 if a.no_reset else 1.0))]
  results = {}
  for label, changes in runs:
    res = walk.walk(a.seconds, generator=a.generator, weights=a.weights, vx=a.vx, trace_every=10, ground=a.ground,
                    slope_deg=a.slope_deg, **changes)
    results[label] = res
    _print_walk(label, res, a)
  if a.json:
    docs = {label: dict(res.metrics(), seconds=a.seconds, generator=a.generator, condition=label, ground=a.ground,
                        slope_deg=a.slope_deg, strike_t=res.strike_t.tolist())
            for label, res in results.items()}
    write_json(a.json, docs if a.both else next(iter(docs.values())))
  if a.out:
    where = "" if a.ground == "flat" else f" on {a.ground}"
    for label, res in results.items():
      tag = "" if len(results) == 1 else "_" + label.replace(" ", "_")
      plots.gait_figure(res, os.path.join(a.out, f"gait{tag}.png"), f"walk{where}, {label}")
      plots.strip_figure(m, res, os.path.join(a.out, f"strip{tag}.png"), f"walk{where}, {label}")
    print(f"  figures: gait*.png, strip*.png in {a.out}")
    if a.ground != "flat":
      plots.course_figure(m, results, os.path.join(a.out, "course.png"), a.ground)
      print(f"  course figure (cf. paper Figs. 9-11): {a.out}/course.png")
  if a.gif:
    res = next(iter(results.values()))
    how = plots.gif(m, res, a.gif, seconds=min(a.seconds, 6.0))
    print(f"  animation: {a.gif} ({how})")
  return 0


def cmd_demo(a):
  from mjxwalk import demo
  t, q, info = demo.record(seconds=a.seconds)
  os.makedirs(a.out_dir, exist_ok=True)
  csv = os.path.join(a.out_dir, demo.DEMO_CSV)
  demo.write_csv(csv, t, q, comment=(
      "mjxwalk demonstration gait: one stride of the pattern controller's commanded joint angles,\n"
      f"averaged over {info['cycles']} steady strides, row k at phi_ref = {info['phase0']} + omega k dt.\n"
      "Made by `mjxwalk demo`. Columns: time, then joint angles in rad (biped.JOINTS order)."))
  p = demo.learn(t, q, phase0=info["phase0"])
  demo.save_weights(os.path.join(a.out_dir, demo.WEIGHTS_JSON), p, dict(info, source_csv=demo.DEMO_CSV))
  print(f"demo: {info['cycles']} strides of {info['stride_s']:.3f} s, step {info['step_s']:.3f} s, "
        f"{info['speed_mps']:.3f} m/s -> {csv}")
  return 0


def cmd_learn(a):
  from mjxwalk import demo
  t, q = demo.read_csv(a.csv)
  p = demo.learn(t, q, period=a.period, phase0=a.phase0, n_kernels=a.kernels, method=a.method)
  rms = demo_rms(p, t, q, a.period, a.phase0)
  demo.save_weights(a.out, p, dict(source_csv=os.path.abspath(a.csv), method=a.method, rms_rad=rms.tolist()))
  print(f"learned {a.kernels} kernels x 4 joints from {a.csv}: RMS error per joint "
        + ", ".join(f"{v:.4f}" for v in rms) + f" rad -> {a.out}")
  return 0


def demo_rms(p, t, q, period, phase0):
  """RMS error (4,) of the learned primitives run open loop over one period of the demo."""
  import numpy as np
  from mjxwalk import demo
  return np.asarray(demo.reproduction_error(p, t, q, period, phase0))


def cmd_sweep(a):
  from mjxwalk import spec, sweep
  if a.num_processes < 1:
    raise sweep.SweepError(f"--num-processes must be at least 1, got {a.num_processes}")
  if not 0 <= a.process_id < a.num_processes:
    raise sweep.SweepError(f"--process-id {a.process_id} is not allowed: 0..{a.num_processes - 1} "
                           f"for --num-processes {a.num_processes}")
  sp = spec.load(a.config, dict(spec.protocol_override(t) for t in a.protocol))
  if a.coordinator:  # one process per host, each taking its share of the cases
    import jax
    jax.distributed.initialize(a.coordinator, num_processes=a.num_processes, process_id=a.process_id)
  share = f" (share {a.process_id} of {a.num_processes})" if a.num_processes > 1 else ""
  print(f"mjxwalk sweep {sp.name}: {sweep.case_table(sp)['force'].size} cases{share} on {sweep.device_name()} -> {a.out}")
  man = sweep.run(sp, a.out, resume=a.resume, weights=a.weights, progress=not a.quiet,
                  process=(a.process_id, a.num_processes), traces=trace_folder())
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
  from mjxwalk import spec, study, sweep
  sp = spec.load(a.config, dict(spec.protocol_override(t) for t in a.protocol))
  if not sp.params:
    raise spec.SpecError(f"{a.config}: a study needs a [params] grid (e.g. K0, alpha, anneal, omega0)")
  n_g = len(sp.gaits())
  print(f"mjxwalk study {sp.name}: {n_g} grid points x {sweep.case_table(sp)['force'].size // n_g} push cases "
        f"on {sweep.device_name()} -> {a.out}")
  doc = study.run(sp, a.out, resume=a.resume, weights=a.weights, progress=not a.quiet)
  if doc["status"] != "done":
    print(f"study {doc['status']}: rerun with --resume to continue", file=sys.stderr)
    return 1
  rows = study.read_rows(os.path.join(a.out, "study.csv"))
  names = sorted(sp.params)
  print(f"  {'condition':10s}" + "".join(f"{n:>8s}" for n in names) +
        f"{'steady':>8s}{'period':>8s}{'speed':>8s}{'w_hat':>8s}{'conv':>6s}{'fwd N':>8s}{'bwd N':>8s}")
  for r in rows:
    print(f"  {r['condition']:10s}" + "".join(f"{r[n]:8.3g}" for n in names) +
          f"{str(r['steady']):>8s}{r['period_s']:8.3f}{r['speed_mps']:8.3f}{r['omega_hat']:8.3f}"
          f"{r['steps_to_converge']:6.0f}{r['mean_forward_N']:8.2f}{r['mean_backward_N']:8.2f}")
  if not a.no_figures:
    _study_figures(a.out, rows)
  print(f"  {doc['timings']['total_s']:.0f} s; wrote {a.out}/study.csv, study.json")
  return 0


def _study_figures(out, rows):
  from mjxwalk import plots
  plots.study_heatmaps(rows, os.path.join(out, "study_heatmaps.png"))
  plots.period_vs_alpha(rows, os.path.join(out, "period_vs_alpha.png"))
  print(f"wrote {out}/study_heatmaps.png, period_vs_alpha.png (+ .pdf)")


def _range(name, text, lo, hi):
  """(low, high) from "LOW,HIGH" within [lo, hi]; raises ValueError naming the option."""
  try:
    a, b = (float(x) for x in text.split(","))
  except ValueError:
    raise ValueError(f"{name} must be LOW,HIGH (two numbers), got {text!r}") from None
  if not (math.isfinite(a) and math.isfinite(b) and lo <= a <= b <= hi):
    raise ValueError(f"{name} {text!r} must satisfy {lo:g} <= LOW <= HIGH <= {hi:g}")
  return a, b


def cmd_ground_sweep(a):
  import numpy as np
  from mjxwalk import ground, plots, sweep
  try:
    f_lo, f_hi = _range("--friction", a.friction, 0.01, 5.0)
    s_lo, s_hi = _range("--slope-deg", a.slope_deg, -15.0, 15.0)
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
  print(f"mjxwalk ground-sweep: {a.samples} grounds (friction {f_lo:g}-{f_hi:g}, slope {s_lo:+g}..{s_hi:+g} deg) "
        f"x reset/no_reset, {a.seconds:g} s each, on {sweep.device_name()}")
  import time
  t0 = time.perf_counter()
  r = ground.survival(fr, sl, a.seconds, chunk=a.chunk)
  wall = time.perf_counter() - t0
  os.makedirs(a.out, exist_ok=True)
  ground.write_survival_csv(os.path.join(a.out, "ground_sweep.csv"), r)
  surv = {c: float(1.0 - r["fell"][ci].mean()) for ci, c in enumerate(r["conditions"])}
  doc = dict(samples=a.samples, seed=a.seed, seconds=a.seconds, friction=[f_lo, f_hi], slope_deg=[s_lo, s_hi],
             survival=surv, wall_s=wall, device=sweep.device_name(), friction_assumed=ground.FRICTION)
  write_json(os.path.join(a.out, "ground_sweep.json"), doc)
  for c, v in surv.items():
    print(f"  {c:9s} survival {100 * v:5.1f} % of {a.samples}")
  print(f"  {wall:.0f} s; wrote {a.out}/ground_sweep.csv, ground_sweep.json")
  if not a.no_figures:
    plots.ground_sweep_figure(os.path.join(a.out, "ground_sweep.csv"), os.path.join(a.out, "ground_sweep.png"))
    print(f"wrote {a.out}/ground_sweep.png (+ .pdf)")
  return 0


def cmd_figure(a):
  from mjxwalk import plots, sweep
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
  if a.kind == "study":
    from mjxwalk import study
    if not os.path.exists(os.path.join(a.dir, "study.csv")):
      print(f"mjxwalk figure: error: {a.dir} has no study.csv (run `mjxwalk study` to the end first)", file=sys.stderr)
      return 2
    _study_figures(a.dir, study.read_rows(os.path.join(a.dir, "study.csv")))
    return 0
  from_tolerance = a.kind in ("fig3", "durations")
  need = "tolerance.csv" if from_tolerance else "results.csv"
  if not (os.path.exists(os.path.join(a.dir, need)) if from_tolerance else sweep.results_path(a.dir)):
    print(f"mjxwalk figure: error: {a.dir} has no {need} (run `mjxwalk sweep` to the end first)", file=sys.stderr)
    return 2
  out = a.out or os.path.join(a.dir, f"{a.kind}.png")
  {"fig3": plots.fig3, "map": plots.survival_map, "impulse": plots.impulse_map,
   "durations": plots.durations_map}[a.kind](a.dir, out)
  print(f"wrote {out} (+ .pdf)")
  return 0


def cmd_compare(a):
  from mjxwalk import analysis, sweep
  loaded = []
  for d in (a.a, a.b, *a.rounding):
    res = sweep.results_path(d)
    for need, have in (("results.csv", res), ("tolerance.csv", os.path.isfile(os.path.join(d, "tolerance.csv")))):
      if not have:
        print(f"mjxwalk compare: error: {d} has no {need} (a finished `mjxwalk sweep` folder is needed)", file=sys.stderr)
        return 2
    loaded.append((sweep.read_results_csv(res), analysis.read_tolerance(d)))
  try:
    doc = analysis.compare(loaded[0][0], loaded[1][0], loaded[0][1], loaded[1][1], [r for r, _ in loaded[2:]])
  except analysis.CompareError as e:
    print(f"mjxwalk compare: error: {e}", file=sys.stderr)
    return 2
  doc.update(a=a.a, b=a.b, **(dict(rounding=a.rounding) if a.rounding else {}))
  print(f"mjxwalk compare {a.a} vs {a.b}: {doc['cases_run_in_both']} cases run in both, "
        f"{100 * doc['same_outcome']:.2f} % same outcome ({doc['cases_differing']} differ)")
  for g, e in doc["groups"].items():
    print(f"  {g:20s} {100 * e['same_outcome']:6.2f} % of {e['cases']}")
  if doc["curves"]:
    print(f"  tolerance curves: {doc['curves_within_one_step']} of {doc['curves']} within one force step; "
          f"largest gap {doc['curve_max_gap_N']:.2f} N, mean {doc['curve_mean_gap_N']:.3f} N")
  pct = lambda x: "no case" if x is None else f"{100 * x:.2f} %"
  bb = doc["boundary_band"]
  if bb["width_median_N"] is not None:
    print(f"  {a.a}'s boundary bands (below: every case tolerated, above: every case fell; width median "
          f"{bb['width_median_N']:.2f} N, largest {bb['width_max_N']:.2f} N) hold {bb['cases_inside']} cases")
  for o in bb["outside"]:
    where = "outside them" if o["margin_steps"] == 0 else f"{o['margin_steps']} force step(s) further out"
    print(f"    {where}: {pct(o['same_outcome'])} same outcome ({o['cases_differing']} of {o['cases']} differ)")
  for d, f in zip(a.rounding, doc.get("rounding_floor", ())):
    print(f"  rounding floor: {a.a} vs {d}: {pct(f['same_outcome'])} same outcome ({f['cases_differing']} differ)")
  if a.rounding:
    print(f"  outside the {doc['rounding_sensitive']} rounding-sensitive cases: {pct(doc['same_outcome_robust'])} "
          f"same outcome ({doc['cases_differing_robust']} of {doc['cases_robust']} differ)")
  if a.json:
    write_json(a.json, doc)
  if a.plot:
    from mjxwalk import plots
    names = tuple(os.path.basename(os.path.normpath(d)) for d in (a.a, a.b))
    plots.compare_map(loaded[0][0], loaded[1][0], a.plot, names if names[0] != names[1] else ("a", "b"))
    print(f"wrote {a.plot} (+ .pdf)")
  return 0


def cmd_response(a):
  from mjxwalk import biped, plots, rollout, walk
  import jax.numpy as jnp
  conds = {"both": ("reset", "no_reset"), "reset": ("reset",), "no_reset": ("no_reset",)}[
      "no_reset" if a.no_reset else a.condition]
  results = {}
  for cond in conds:
    reset = 1.0 if cond == "reset" else 0.0
    try:
      t0 = walk.push_time(a.phase, a.settle, reset=reset)
    except ValueError as e:
      print(f"mjxwalk response: {cond}: {e}", file=sys.stderr)
      return 1
    push = rollout.Push(force=jnp.asarray(a.force, float), t_start=jnp.asarray(t0, float), duration=jnp.asarray(a.duration, float))
    res = walk.walk(t0 + a.after, push=push, trace_every=5, reset=reset)
    label = "with phase reset" if cond == "reset" else "without phase reset"
    results[label] = (res, t0, a.duration)
    print(f"{label}: push {a.force:+g} N for {a.duration:g} s at phi_ref = {a.phase:g} rad (t = {t0:.3f} s): "
          + (f"fell at {res.fall_time:.2f} s ({res.fall_cause})" if res.fell else f"walks on ({res.steps} steps)"))
  out = a.out or f"response_{a.force:+g}N_{a.phase:g}rad.png"
  plots.response_figure(biped.load_model(), results, out,
                        f"Push of {a.force:+g} N for {a.duration:g} s at phi_ref = {a.phase:g} rad (cf. paper Figs. 4, 5)")
  print(f"wrote {out} (+ .pdf)")
  return 0


def _opt_level(text):
  """--kernel-opt-level: one of spec.KERNEL_OPT_LEVELS (argparse reports a bad one and exits 2)."""
  from mjxwalk import spec
  value = int(text) if text.isdigit() else text
  if not spec.is_kernel_opt_level(value):
    raise argparse.ArgumentTypeError(f"{text!r} is not allowed; allowed: {', '.join(map(str, spec.KERNEL_OPT_LEVELS))}")
  return value


def cmd_bench(a):
  from mjxwalk import bench, physics
  batches = [int(x) for x in a.batches.split(",")]
  try:
    opts = bench.parse_variant(a.solver)
    variants = [bench.parse_variant(v) for v in a.variants.split(";") if v.strip()]
  except ValueError as e:
    print(f"mjxwalk bench: error: {e}", file=sys.stderr)
    return 2
  emit = (lambda doc: write_json(a.json, doc)) if a.json else None  # after every measurement
  doc = bench.run(batches, a.window_steps, a.windows, a.baseline_seconds, a.procs, opts, variants, a.variant_batch,
                  emit, a.linalg, a.kernel_opt_level, physics.Loops(a.solver_loop, a.line_search))
  if a.plot:
    bench.plot(doc, a.plot)
  return 0


def cmd_scaling(a):
  from mjxwalk import scaling, spec
  spec.load(a.config)  # a bad config is named here, before any sweep starts
  try:
    counts = [int(x) for x in a.devices.split(",")]
  except ValueError:
    counts = []
  if not counts or min(counts) < 1:
    print(f"mjxwalk scaling: error: --devices {a.devices!r} must be a comma-separated list of counts >= 1",
          file=sys.stderr)
    return 2
  have = 0 if a.cpu else scaling.gpu_count()
  if have and max(counts) > have:
    print(f"mjxwalk scaling: error: --devices asks for {max(counts)} GPUs; this host has {have}", file=sys.stderr)
    return 2
  print(f"mjxwalk scaling {a.config}: {counts} {'GPUs' if have else 'forced CPU devices'} -> {a.out}")
  doc = scaling.run(a.config, counts, a.out, gpus=bool(have), protocol=a.protocol)
  if a.json:
    write_json(a.json, doc)
  if a.plot:
    scaling.plot(doc, a.plot)
  return 0


def _jitter_line(rep, extra):
  return (f"  loop jitter: p50 {rep['jitter_p50_us']:.1f} us, p99 {rep['jitter_p99_us']:.1f} us, "
          f"max {rep['jitter_max_us']:.1f} us; missed ticks {rep['missed_ticks']}; {extra}")


def cmd_hw(a):
  from mjxwalk import biped, walk
  from mjxwalk.hardware import loop, robots
  if a.backend == "idle":
    rep = loop.idle(a.rate, a.seconds)
    print(f"mjxwalk hw --backend idle: the pacing loop alone, {rep['ticks']} ticks at {a.rate:g} Hz")
    print(_jitter_line(rep, f"{rep['ticks_late_100us']} ticks late by > 100 us"))
    if a.json:
      write_json(a.json, rep)
    return 0
  m = biped.load_model()
  p = walk.default_params(weights=a.weights, reset=0.0 if a.no_reset else 1.0)
  cs, qpos, qvel = walk.start(m, p)
  safety = loop.Safety(watchdog_s=a.watchdog_ms / 1000.0, safe=a.safe, on_fault=a.on_fault)
  if a.backend == "mujoco":
    robot = robots.MujocoRobot(qpos, qvel)
  else:
    robot = robots.UdpRobot(a.host, a.port)
  try:
    rep = loop.run(robot, p, cs, rate=a.rate, seconds=a.seconds, safety=safety, log_path=a.log)
  finally:
    robot.close()
  print(f"mjxwalk hw --backend {a.backend}: {rep['ticks']} ticks at {a.rate:g} Hz, {rep['steps']} heel strikes, "
        f"stop: {rep['stop_reason'] or 'time'}")
  print(f"  controller tick (CPU jit): p50 {rep['tick_p50_us']:.1f} us, p99 {rep['tick_p99_us']:.1f} us, "
        f"max {rep['tick_max_us']:.1f} us")
  print(_jitter_line(rep, f"watchdog trips {rep['watchdog_trips']}"))
  if rep["link"]:
    print(f"  link: {rep['link']}")
  if a.json:
    write_json(a.json, rep)
  return 0 if not rep["fell"] else 1


def cmd_robot_sim(a):
  from mjxwalk import biped, walk
  from mjxwalk.hardware import sim_server
  m = biped.load_model()
  _, qpos, qvel = walk.start(m, walk.default_params())
  print(f"robot-sim: MuJoCo C biped at {a.rate:g} Hz on udp://{a.host}:{a.port}, waiting for a client", flush=True)
  stats = sim_server.serve(a.port, a.host, a.rate, a.seconds, a.watchdog_ms / 1000.0, qpos, qvel, wait_s=a.wait)
  print(f"robot-sim: {stats}")
  return 0


def build_parser():
  ap = argparse.ArgumentParser(prog="mjxwalk", description=__doc__.splitlines()[0] if __doc__ else None)
  sub = ap.add_subparsers(dest="cmd", required=True)

  w = sub.add_parser("walk", help="walk the biped from the default start and report the gait")
  w.add_argument("--seconds", type=positive_float("--seconds"), default=20.0)
  w.add_argument("--no-reset", action="store_true", help="disable the phase reset of Eq. (11)")
  w.add_argument("--both", action="store_true", help="walk twice, with and without the phase reset")
  w.add_argument("--ground", choices=("flat", "patches", "slope", "seesaw"), default="flat",
                 help="patches: carpet/cork/metal friction; slope: see --slope-deg; seesaw: paper Fig. 8")
  w.add_argument("--slope-deg", type=finite_float("--slope-deg"), default=0.0, help="uphill > 0 (ground slope)")
  w.add_argument("--reset-off-at", type=positive_float("--reset-off-at"), default=None, metavar="T",
                 help="switch the phase reset off at T seconds")
  w.add_argument("--generator", choices=("dmp", "pattern"), default="dmp")
  w.add_argument("--weights", default=None, help="DMP weights JSON (default: the shipped ones)")
  w.add_argument("--vx", type=finite_float("--vx"), default=0.4, help="start speed, m/s")
  w.add_argument("--json", default=None, metavar="FILE")
  w.add_argument("--out", default=None, metavar="DIR", help="write gait.png and strip.png here")
  w.add_argument("--gif", default=None, metavar="FILE")
  w.set_defaults(fn=cmd_walk)

  d = sub.add_parser("demo", help="remake the demonstration gait and the DMP weights learned from it")
  d.add_argument("--seconds", type=positive_float("--seconds"), default=20.0)
  d.add_argument("--out-dir", default=os.path.join(os.path.dirname(__file__), "data"))
  d.set_defaults(fn=cmd_demo)

  lr = sub.add_parser("learn", help="learn DMP weights from a demo CSV (time + 4 joint angles)")
  lr.add_argument("csv")
  lr.add_argument("--out", required=True, metavar="FILE")
  lr.add_argument("--period", type=positive_float("--period"), default=None,
                  help="stride period, s (default: the CSV holds exactly one)")
  lr.add_argument("--phase0", type=finite_float("--phase0"), default=0.8,
                  help="phi_ref of the first row, rad (a left heel strike: alpha)")
  lr.add_argument("--kernels", type=int, default=25)
  lr.add_argument("--method", choices=("batch", "incremental"), default="batch")
  lr.set_defaults(fn=cmd_learn)
  sw = sub.add_parser("sweep", help="run a perturbation sweep config (TOML) into a results folder")
  sw.add_argument("config")
  sw.add_argument("--out", required=True, metavar="DIR")
  sw.add_argument("--resume", action="store_true", help="continue an interrupted sweep in DIR")
  sw.add_argument("--weights", default=None, help="DMP weights JSON (default: the shipped ones)")
  sw.add_argument("--quiet", action="store_true", help="no progress line")
  sw.add_argument("--protocol", action="append", default=[], metavar="KEY=VALUE",
                  help="replace a [protocol] setting of the config, e.g. chunk=32768 or solver_iterations=2")
  sw.add_argument("--num-processes", type=int, default=1, metavar="N",
                  help="run as one of N processes (one per host), each taking every N-th case")
  sw.add_argument("--process-id", type=int, default=0, metavar="I", help="this process's share, 0..N-1")
  sw.add_argument("--coordinator", default=None, metavar="HOST:PORT",
                  help="jax.distributed coordinator (process 0's address): the processes meet at a barrier "
                       "and process 0 writes the merged results into the shared --out")
  sw.set_defaults(fn=cmd_sweep)

  st = sub.add_parser("study", help="a parameter study (K0, alpha, anneal, omega0 x condition): gait metrics, "
                      "push robustness and heatmaps")
  st.add_argument("config")
  st.add_argument("--out", required=True, metavar="DIR")
  st.add_argument("--resume", action="store_true", help="continue an interrupted study in DIR")
  st.add_argument("--weights", default=None)
  st.add_argument("--quiet", action="store_true")
  st.add_argument("--no-figures", action="store_true", help="only the CSV/JSON (e.g. where matplotlib is missing)")
  st.add_argument("--protocol", action="append", default=[], metavar="KEY=VALUE")
  st.set_defaults(fn=cmd_study)

  gs = sub.add_parser("ground-sweep", help="survival over randomised floor friction and slope, with and without reset")
  gs.add_argument("--samples", type=int, default=256)
  gs.add_argument("--friction", default="0.1,1.0", metavar="LOW,HIGH", help="floor sliding friction range")
  gs.add_argument("--slope-deg", default="-4,4", metavar="LOW,HIGH", help="slope range, uphill > 0")
  gs.add_argument("--seconds", type=positive_float("--seconds"), default=15.0)
  gs.add_argument("--seed", type=int, default=0)
  gs.add_argument("--chunk", type=int, default=64, help="walks per compiled batch (GPU: thousands)")
  gs.add_argument("--out", required=True, metavar="DIR")
  gs.add_argument("--no-figures", action="store_true")
  gs.set_defaults(fn=cmd_ground_sweep)

  fg = sub.add_parser("figure", help="draw a figure from a sweep's results folder")
  fg.add_argument("kind", choices=("fig3", "map", "impulse", "durations", "hwlog", "study"))
  fg.add_argument("dir", help="a sweep's results folder (hwlog: an `mjxwalk hw --log` file)")
  fg.add_argument("--out", default=None, metavar="PNG", help="default: DIR/KIND.png")
  fg.set_defaults(fn=cmd_figure)

  cp = sub.add_parser("compare", help="two sweeps of one grid case by case (e.g. solver settings): same outcomes, "
                      "tolerance-curve gaps")
  cp.add_argument("a", help="a finished sweep folder (the reference)")
  cp.add_argument("b", help="another sweep folder of the same grid")
  cp.add_argument("--rounding", nargs="+", default=[], metavar="DIR",
                  help="sweeps of the same grid with a's settings but other rounding (e.g. --protocol linalg=inline, "
                  "another card): the cases whose outcome they change are set apart as rounding-sensitive")
  cp.add_argument("--json", default=None, metavar="FILE")
  cp.add_argument("--plot", default=None, metavar="FILE.png",
                  help="force x phase map of where the two differ, with a's boundary bands")
  cp.set_defaults(fn=cmd_compare)

  rp = sub.add_parser("response", help="one push at a phase, with and without reset (paper Figs. 4, 5)")
  rp.add_argument("--force", type=finite_float("--force"), required=True, help="N, forward > 0")
  rp.add_argument("--phase", type=finite_float("--phase"), required=True, help="phi_ref at the push, rad")
  rp.add_argument("--duration", type=positive_float("--duration"), default=0.1)
  rp.add_argument("--condition", choices=("both", "reset", "no_reset"), default="both")
  rp.add_argument("--no-reset", action="store_true", help="only the run without reset")
  rp.add_argument("--settle", type=positive_float("--settle"), default=10.0, help="s of walking before the push")
  rp.add_argument("--after", type=positive_float("--after"), default=5.0, help="s simulated after the push")
  rp.add_argument("--out", default=None, metavar="PNG")
  rp.set_defaults(fn=cmd_response)
  b = sub.add_parser("bench", help="sweep-kernel throughput vs a MuJoCo C + numpy baseline")
  b.add_argument("--batches", default="256,1024", help="comma-separated batch sizes")
  b.add_argument("--window-steps", type=int, default=1000)
  b.add_argument("--windows", type=int, default=3, help="timed windows per batch size (median)")
  b.add_argument("--baseline-seconds", type=float, default=10.0, help="0: skip the baseline")
  b.add_argument("--procs", type=int, default=None, help="baseline processes (default: one per core)")
  b.add_argument("--solver", default="default", metavar="VARIANT",
                 help="solver settings of the batch scan, e.g. iterations=2,ls_iterations=2,solver=cg,eulerdamp=0")
  b.add_argument("--variants", default="", metavar="V1;V2",
                 help="';'-separated solver variants, each measured at --variant-batch")
  b.add_argument("--variant-batch", type=int, default=None, help="default: the best batch of the scan")
  b.add_argument("--linalg", default="auto", choices=LINALG_CHOICES,
                 help="the step's factorizations: MJX's (mjx) or written out (inline); auto, as a sweep: inline on a GPU")
  b.add_argument("--kernel-opt-level", default="auto", type=_opt_level, metavar="LEVEL",
                 help="LLVM's level for the kernel: 0-3, default (XLA's), auto (as a sweep: 1 on a GPU)")
  for flag, what in (("--solver-loop", "the solver's iterations"), ("--line-search", "each line search")):
    b.add_argument(flag, default="unrolled", choices=LOOP_CHOICES,
                   help=f"{what} written out (unrolled) or kept as a loop (scan), as a sweep's protocol; only "
                        "where the solver is mjxwalk's, at few iterations (physics.UNROLL_MAX; e.g. --solver "
                        "iterations=2,ls_iterations=4)")
  b.add_argument("--json", default=None, metavar="FILE")
  b.add_argument("--plot", default=None, metavar="PNG")
  b.set_defaults(fn=cmd_bench)
  sc = sub.add_parser("scaling", help="the same sweep on 1, 2, 4, ... devices: wall time, efficiency, same outcomes")
  sc.add_argument("config")
  sc.add_argument("--out", required=True, metavar="DIR", help="one sweep folder per device count")
  sc.add_argument("--devices", default="1,2,4", metavar="N1,N2", help="device counts (default 1,2,4)")
  sc.add_argument("--cpu", action="store_true", help="forced host CPU devices even where there are GPUs")
  sc.add_argument("--protocol", action="append", default=[], metavar="KEY=VALUE")
  sc.add_argument("--json", default=None, metavar="FILE")
  sc.add_argument("--plot", default=None, metavar="PNG")
  sc.set_defaults(fn=cmd_scaling)

  hw = sub.add_parser("hw", help="run the controller tick by tick against a robot (1 kHz, CPU jit)")
  hw.add_argument("--backend", choices=("mujoco", "udp", "idle"), default="mujoco",
                  help="idle: the pacing loop alone, no controller or robot (is this machine quiet enough?)")
  hw.add_argument("--rate", type=positive_float("--rate"), default=1000.0, help="Hz")
  hw.add_argument("--seconds", type=positive_float("--seconds"), default=20.0)
  hw.add_argument("--host", default="127.0.0.1", help="UDP robot address")
  hw.add_argument("--port", type=int, default=47010)
  hw.add_argument("--watchdog-ms", type=positive_float("--watchdog-ms"), default=20.0)
  hw.add_argument("--safe", choices=("zero", "damping"), default="damping", help="the safe output")
  hw.add_argument("--on-fault", choices=("stop", "recover"), default="recover")
  hw.add_argument("--no-reset", action="store_true")
  hw.add_argument("--weights", default=None)
  hw.add_argument("--log", default=None, metavar="NPZ", help="every tick's sensors, commands and timing")
  hw.add_argument("--json", default=None, metavar="FILE")
  hw.add_argument("--cpu", type=int, default=None, help="core to pin the loop to (default: the last)")
  hw.set_defaults(fn=cmd_hw)

  rs = sub.add_parser("robot-sim", help="a simulated robot (MuJoCo C, 1 kHz) behind the UDP robot link")
  rs.add_argument("--port", type=int, default=47010)
  rs.add_argument("--host", default="127.0.0.1", help="bind address (default: loopback only)")
  rs.add_argument("--rate", type=positive_float("--rate"), default=1000.0)
  rs.add_argument("--seconds", type=positive_float("--seconds"), default=None, help="robot time, then exit")
  rs.add_argument("--watchdog-ms", type=positive_float("--watchdog-ms"), default=50.0)
  rs.add_argument("--wait", type=positive_float("--wait"), default=60.0, help="s to wait for a client")
  rs.set_defaults(fn=cmd_robot_sim)
  return ap


def use_all_cpu_cores():
  """On the CPU, one XLA host device per core, so sweeps shard over all cores (set before jax starts).

  Harmless on a GPU machine: it only adds CPU devices, and the default backend stays the GPU.
  """
  flags = os.environ.get("XLA_FLAGS", "")
  if "xla_force_host_platform_device_count" not in flags:  # read when the CPU backend starts
    n = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    os.environ["XLA_FLAGS"] = f"{flags} --xla_force_host_platform_device_count={n}".strip()


def _cache_folder():
  where = os.environ.get("MJXWALK_CACHE", os.path.join(os.path.expanduser("~"), ".cache", "mjxwalk", "xla"))
  return None if where == "off" else where


def trace_folder():
  """Where a sweep keeps its traced programs (aot.trace): MJXWALK_CACHE/traces, or None ("off")."""
  where = _cache_folder()
  return None if where is None else os.path.join(where, "traces")


def use_compilation_cache():
  """JAX's persistent compilation cache in MJXWALK_CACHE (default ~/.cache/mjxwalk/xla; "off":
  none), so a second sweep or benchmark of the same shapes skips XLA's compile."""
  where = _cache_folder()
  if where is None:
    return
  import jax
  jax.config.update("jax_compilation_cache_dir", where)
  jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)  # the small programs too (setup, refill)


def start_backends():
  """Starts JAX's backends in a thread and returns it: a GPU's (its driver, context and memory
  pool: seconds) comes up while this thread imports MJX and reads the config. The first call that
  needs a device waits for it (JAX starts its backends once, under a lock), and raises what
  starting them raised."""
  import jax

  def start():
    try:
      jax.devices()
    except Exception:  # noqa: BLE001 (raised again, in the main thread, by the call that needs a device)
      pass
  t = threading.Thread(target=start, name="mjxwalk-backends", daemon=True)
  t.start()
  return t


def pin_to_one_core(core=None):
  """Pins this process (and the threads XLA starts later) to one core: for a 1 kHz loop, XLA's
  thread pool handing tiny ops between cores costs more than the ops (p50 ~140 us -> ~30 us here)."""
  if hasattr(os, "sched_setaffinity"):
    cores = sorted(os.sched_getaffinity(0))
    target = {cores[-1] if core is None else core}
    tids = os.listdir("/proc/self/task") if os.path.isdir("/proc/self/task") else ["0"]
    for tid in tids:  # threads already started (XLA's pools) as well as this one
      try:
        os.sched_setaffinity(int(tid), target)
      except OSError:
        pass


def main(argv=None):
  args = build_parser().parse_args(argv)
  if args.cmd == "hw":
    pin_to_one_core(args.cpu)
    import jax
    jax.config.update("jax_cpu_enable_async_dispatch", False)  # run each tick on this thread
  elif args.cmd != "robot-sim":
    use_all_cpu_cores()
    use_compilation_cache()
    if args.cmd in ("sweep", "study") and not getattr(args, "coordinator", None):  # distributed: initialize first
      start_backends()
  from mjxwalk.demo import DemoError
  from mjxwalk.spec import SpecError
  from mjxwalk.sweep import SweepError
  try:
    return args.fn(args)
  except (DemoError, SpecError, SweepError) as e:
    print(f"mjxwalk {args.cmd}: error: {e}", file=sys.stderr)
    return 2


def run():
  """The `mjxwalk` console script: main(), then the process's end without the interpreter's
  teardown. The exit's handlers run (logging's flush, JAX's clean-up, weakref finalizers) and the
  streams are flushed, as a normal exit would; then os._exit skips freeing a sweep's objects and
  JAX's runtime one by one, which the OS does at once (after a warm Fig. 3 on an H200: 0.42 s
  against 1.37 s; after a tiny sweep on 2 cores: 0.09 s against 0.4-0.7 s). An exception or SystemExit from main() (an argparse usage error) takes the normal exit.
  Python callers use main()."""
  code = main()
  atexit._run_exitfuncs()  # noqa: SLF001 (the handlers a normal exit runs; os._exit runs none)
  for stream in (sys.stdout, sys.stderr):
    try:
      stream.flush()
    except (OSError, ValueError):  # a closed pipe or stream: nothing more can reach it
      pass
  os._exit(code or 0)


if __name__ == "__main__":
  run()
