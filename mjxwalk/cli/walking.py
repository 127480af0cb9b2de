"""The commands that walk the robot: walk, demo, learn, response."""

import os
import sys

from mjxwalk.base import files, paper
from mjxwalk.base.spec import robot_file


def _print_walk(label, res, a):
  print(
    f"mjxwalk walk: {a.seconds:g} s, generator {a.generator}, ground {a.ground}"
    + (f" {a.slope_deg:+g} deg" if a.ground == "slope" else "")
    + f", {label}"
  )
  print(f"  {'':24s}{'mjxwalk':>10s}{'paper':>10s}")
  print(f"  {'steps':24s}{res.steps:>10d}{'':>10s}")
  print(f"  {'fell':24s}{str(res.fell) + (f' @ {res.fall_time:.2f}s ({res.fall_cause})' if res.fell else ''):>10s}")
  print(f"  {'steady step period [s]':24s}{res.period_s:>10.3f}{paper.GAIT['period_s']:>10.2f}")
  print(f"  {'speed [m/s]':24s}{res.speed_mps:>10.3f}{paper.GAIT['speed_mps']:>10.2f}")
  print(f"  {'adapted omega_hat [rad/s]':24s}{res.omega_hat:>10.3f}{'':>10s}")


def cmd_walk(a):
  from mjxwalk import plots
  from mjxwalk.robot import ground, walk

  name = robot_file(a.model)
  try:
    m = ground.load(a.ground, a.slope_deg, name=name)
  except ground.GroundError as e:
    print(f"mjxwalk walk: error: {e}", file=sys.stderr)
    return 2
  base = {}
  if a.reset_off_at is not None:
    base["reset_until"] = a.reset_off_at
  if a.both:
    runs = [("with reset", dict(base, reset=1.0)), ("no reset", dict(base, reset=0.0))]
  else:
    cond = "no reset" if a.no_reset else (f"reset off at {a.reset_off_at:.1f} s" if a.reset_off_at else "with reset")
    runs = [(cond, dict(base, reset=0.0 if a.no_reset else 1.0))]
  results = {}
  for label, changes in runs:
    res = walk.walk(
      a.seconds,
      model=name,
      generator=a.generator,
      weights=a.weights,
      vx=a.vx,
      trace_every=10,
      ground=a.ground,
      slope_deg=a.slope_deg,
      **changes,
    )
    results[label] = res
    _print_walk(label, res, a)
  if a.json:
    docs = {
      label: dict(
        res.metrics(),
        seconds=a.seconds,
        generator=a.generator,
        condition=label,
        ground=a.ground,
        slope_deg=a.slope_deg,
        strike_t=res.strike_t.tolist(),
      )
      for label, res in results.items()
    }
    files.write_json(a.json, docs if a.both else next(iter(docs.values())))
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


def robot_layout(model: str):
  """(joints, legs) of a --robot's value: its joints leg by leg, and joints per leg."""
  from mjxwalk.core import biped

  facts = biped.robot_facts(biped.load_model(robot_file(model)))
  return facts.get("joints", biped.JOINTS), biped.robot_legs(facts)


def cmd_demo(a):
  from mjxwalk.robot import demo, walk

  joints, legs = robot_layout(a.model)
  t, q, info = walk.record_demo(seconds=a.seconds, model=robot_file(a.model))
  os.makedirs(a.out_dir, exist_ok=True)
  csv = os.path.join(a.out_dir, demo.DEMO_CSV)
  demo.write_csv(
    csv,
    t,
    q,
    comment=(
      "mjxwalk demonstration gait: one stride of the pattern controller's commanded joint angles,\n"
      f"averaged over {info['cycles']} steady strides, row k at phi_ref = {info['phase0']} + omega k dt.\n"
      "Made by `mjxwalk demo`. Columns: time, then joint angles in rad (the robot's joints, leg by leg)."
    ),
    joints=joints,
  )
  p = demo.learn(t, q, phase0=info["phase0"], legs=legs)
  demo.save_weights(os.path.join(a.out_dir, demo.WEIGHTS_JSON), p, dict(info, source_csv=demo.DEMO_CSV), joints)
  print(
    f"demo: {info['cycles']} strides of {info['stride_s']:.3f} s, step {info['step_s']:.3f} s, "
    f"{info['speed_mps']:.3f} m/s -> {csv}"
  )
  return 0


def cmd_learn(a):
  from mjxwalk.robot import demo

  joints, legs = robot_layout(a.model)
  t, q = demo.read_csv(a.csv, joints)
  p = demo.learn(t, q, period=a.period, phase0=a.phase0, n_kernels=a.kernels, method=a.method, legs=legs)
  rms = demo_rms(p, t, q, a.period, a.phase0, legs)
  meta = dict(source_csv=os.path.abspath(a.csv), method=a.method, rms_rad=rms.tolist())
  demo.save_weights(a.out, p, meta, joints)
  print(
    f"learned {a.kernels} kernels x {len(joints)} joints from {a.csv}: RMS error per joint "
    + ", ".join(f"{v:.4f}" for v in rms)
    + f" rad -> {a.out}"
  )
  return 0


def demo_rms(p, t, q, period, phase0, legs=(2, 2)):
  """RMS error (J,) of the learned primitives run open loop over one period of the demo."""
  import numpy as np

  from mjxwalk.robot import demo

  return np.asarray(demo.reproduction_error(p, t, q, period, phase0, legs=legs))


def cmd_response(a):
  import jax.numpy as jnp

  from mjxwalk import plots
  from mjxwalk.core import biped, rollout
  from mjxwalk.robot import walk

  conds = {"both": ("reset", "no_reset"), "reset": ("reset",), "no_reset": ("no_reset",)}[
    "no_reset" if a.no_reset else a.condition
  ]
  name, results, outcomes = robot_file(a.model), {}, {}
  for cond in conds:
    reset = 1.0 if cond == "reset" else 0.0
    try:
      t0 = walk.push_time(a.phase, a.settle, model=name, reset=reset)
    except ValueError as e:
      print(f"mjxwalk response: {cond}: {e}", file=sys.stderr)
      return 1
    push = rollout.Push(
      force=jnp.asarray(a.force, float), t_start=jnp.asarray(t0, float), duration=jnp.asarray(a.duration, float)
    )
    res = walk.walk(t0 + a.after, push=push, trace_every=5, model=name, reset=reset)
    label = "with phase reset" if cond == "reset" else "without phase reset"
    results[label] = (res, t0, a.duration)
    outcomes[cond] = dict(
      fell=bool(res.fell),
      fall_s_after_push=float(res.fall_time - t0) if res.fell else None,
      fall_cause=res.fall_cause if res.fell else None,
      steps=int(res.steps),
      push_t_s=float(t0),
    )
    print(
      f"{label}: push {a.force:+g} N for {a.duration:g} s at phi_ref = {a.phase:g} rad (t = {t0:.3f} s): "
      + (f"fell at {res.fall_time:.2f} s ({res.fall_cause})" if res.fell else f"walks on ({res.steps} steps)")
    )
  out = a.out or f"response_{a.force:+g}N_{a.phase:g}rad.png"
  plots.response_figure(
    biped.load_model(name),
    results,
    out,
    f"Push of {a.force:+g} N for {a.duration:g} s at phi_ref = {a.phase:g} rad (cf. paper Figs. 4, 5)",
  )
  print(f"wrote {out} (+ .pdf)")
  if a.json:
    doc = dict(force_N=a.force, phase_rad=a.phase, duration_s=a.duration, settle_s=a.settle, after_s=a.after)
    files.write_json(a.json, dict(doc, model=a.model, conditions=outcomes))
    print(f"wrote {a.json}")
  return 0
