"""Parameter studies: what K0, annealing, alpha and omega0 do to the gait and to its robustness.

A study config is a sweep config (sweeps/k0_alpha.toml) whose [params] grid spans the controller
parameters. For every grid point (condition x params, one "gait") the study reports

  * gait metrics from one unpushed walk of `study.walk_s` (all gaits vmapped in one program):
    steady gait or not, step period, speed, omega_hat at the end, steps to converge;
  * robustness from the nested push sweep (the sweep engine, same gaits): the mean tolerated
    forward and backward force over the visited phases.

`gait_metrics` and `walk_gaits` are the pure part; `run` is the shell (files, the push sweep).
"""

import functools
import json
import math
import os
import time

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.base import files, paper
from mjxwalk.base.constants import strike_capacity
from mjxwalk.core import biped, rollout
from mjxwalk.engine import programs, sweep
from mjxwalk.robot import gait, variants

METRICS = ("steady", "period_s", "speed_mps", "omega_hat", "steps_to_converge", "mean_forward_N", "mean_backward_N")
PAPER_CHOICE = paper.CHOICE


@functools.partial(jax.jit, static_argnames=("ix", "n_steps"))
def _walk_window(m, ix, gp, cs, d, sm, cs0, d0, n_steps: int):
  """n_steps more of every gait; then a fallen robot is put back at its start (its summary is
  final already), so no time goes into simulating a robot thrashing on the floor: under vmap the
  constraint solver iterates until every member converges, and a fallen one converges slowly."""
  mv = m.values if isinstance(m, variants.Batched) else ()  # each gait's model variant
  sm, cs, d = jax.vmap(
    lambda p, v, cs, d, sm: rollout.rollout(
      variants.model_of(m, v), ix, p, cs, d, rollout.no_push(), n_steps=n_steps, sm=sm
    )[:3]
  )(gp, mv, cs, d, sm)
  back = lambda new, old: jnp.where(sm.fell.reshape(sm.fell.shape + (1,) * (old.ndim - 1)), new, old)
  return sm, jax.tree.map(back, cs0, cs), jax.tree.map(back, d0, d)


def walk_gaits(m, ix, gp, cs0, d0, n_steps: int, max_strikes: int, window_steps: int = 1000) -> rollout.Summary:
  """Walks every gait (leading axis of gp, cs0, d0) n_steps without a push; Summary (G,).

  Runs in windows of window_steps and stops early once every gait has fallen."""
  sm = jax.vmap(lambda t0: rollout.init_summary(max_strikes, t0))(d0.time)
  cs, d, done = cs0, d0, 0
  while done < n_steps:
    k = min(window_steps, n_steps - done)
    sm, cs, d = _walk_window(m, ix, gp, cs, d, sm, cs0, d0, k)
    done += k
    if bool(jnp.all(sm.fell)):
      break
  return sm


def gait_metrics(strike_t, strike_x, fell, omega_hat, steady_tol=0.05, converge_tol=0.02) -> dict:
  """The gait metrics of one walk from its heel-strike times (s) and hip x (m) (NaN past the last).

  steady: no fall and the last 10 stride times (two steps, so a left/right asymmetry is not
  unsteadiness) within steady_tol of each other, relative to their median; period_s: median of
  the last 10 step times; speed_mps: hip distance over time across the last 10 steps;
  steps_to_converge: the heel strike from which every stride time stays within converge_tol of
  the steady one (NaN unless steady); omega_hat: the adapted frequency at the end, rad/s.
  """
  ok = np.isfinite(strike_t)
  t, x = np.asarray(strike_t)[ok], np.asarray(strike_x)[ok]
  nan = float("nan")
  out = dict(
    steady=False,
    period_s=nan,
    speed_mps=nan,
    omega_hat=float(omega_hat),
    steps_to_converge=nan,
    steps=int(t.size),
    fell=bool(fell),
  )
  if t.size < 13:
    return out
  steps = np.diff(t)
  strides = t[2:] - t[:-2]
  last = strides[-10:]
  ref = float(np.median(last))
  out["period_s"] = float(np.median(steps[-10:]))
  out["speed_mps"] = float((x[-1] - x[-11]) / (t[-1] - t[-11]))
  steady = (not fell) and (last.max() - last.min()) / ref < steady_tol
  out["steady"] = bool(steady)
  if steady:
    off = np.abs(strides / ref - 1.0) >= converge_tol
    k = int(np.flatnonzero(off)[-1]) + 1 if off.any() else 0
    out["steps_to_converge"] = float(k + 2)  # stride k ends at strike k + 2 (strikes counted from 0)
  return out


def gait_walks(sp, weights=None, model: str = ""):
  """Walks every gait of the spec (unpushed, study.walk_s, vmapped); list of gait_metrics dicts."""
  m, models = gait.gait_models(sp, model, **sp.solver_options())
  ix = biped.Index.of(m)
  gp, plist = gait.gait_params(sp, weights)
  mx, cs0, d0 = gait.gait_starts(m, plist, models)
  n_steps = int(round(sp.study["walk_s"] / m.opt.timestep))
  sm = jax.device_get(walk_gaits(mx, ix, gp, cs0, d0, n_steps, strike_capacity(sp.study["walk_s"])))
  return [
    gait_metrics(
      sm.strike_t[g], sm.strike_x[g], sm.fell[g], sm.omega_hat[g], sp.study["steady_tol"], sp.study["converge_tol"]
    )
    for g in range(len(plist))
  ]


def combine(sp, walks, push_summary) -> list:
  """One row per gait: condition, the swept params, gait metrics and mean tolerated forces."""
  rows = []
  for g, (cond, vals) in enumerate(sp.gaits()):
    row = dict(gait=g, condition=cond, **{k: float(v) for k, v in vals.items()}, **walks[g])
    for dname in ("forward", "backward"):
      got = [
        e
        for e in push_summary["groups"]
        if e["gait"] == g and e["direction"] == dname and e["duration_s"] == sp.durations[0]
      ]
      v = got[0].get("mean_tolerated_N") if got else None
      row[f"mean_{dname}_N"] = float("nan") if v is None else float(v)
    rows.append(row)
  return rows


def write_rows(path, rows):
  """study.csv: one line per gait, NaN written empty; written atomically."""
  cols = list(rows[0])
  fmt = lambda v: "" if isinstance(v, float) and math.isnan(v) else (f"{v:.6g}" if isinstance(v, float) else str(v))
  lines = [",".join(cols)] + [",".join(fmt(r[c]) for c in cols) for r in rows]
  files.write_text(path, "\n".join(lines) + "\n")


def read_rows(path):
  """study.csv back as a list of dicts (numbers as float, NaN for empty, booleans as bool)."""
  with open(path) as f:
    cols = f.readline().strip().split(",")
    rows = []
    for line in f:
      vals = line.rstrip("\n").split(",")
      r = {}
      for c, v in zip(cols, vals):
        if c in ("condition",):
          r[c] = v
        elif v in ("True", "False"):
          r[c] = v == "True"
        else:
          r[c] = float(v) if v else float("nan")
      rows.append(r)
  return rows


def run(sp, out, resume=False, weights=None, progress=True, model: str = "", force: bool = False) -> dict:
  """Runs a study into `out`: pushes/ (the nested sweep), study.csv, study.json. Returns study.json's doc."""
  sp = gait.with_model(sp, model)
  t0 = time.perf_counter()
  push_dir = os.path.join(out, "pushes")
  man = sweep.run(sp, push_dir, resume=resume, weights=weights, progress=progress, model=model, force=force)
  if man["status"] != "done":
    return dict(status=man["status"])
  with open(os.path.join(push_dir, "summary.json")) as f:
    push_summary = json.load(f)
  t1 = time.perf_counter()
  with programs.numerics(sp.matmul_precision, sp.dtype):  # as the sweep's programs
    walks = gait_walks(sp, weights, model)
  rows = combine(sp, walks, push_summary)
  write_rows(os.path.join(out, "study.csv"), rows)
  doc = dict(
    name=sp.name,
    status="done",
    device=man["device"],
    gaits=len(rows),
    push_cases=man["cases"],
    timings=dict(pushes_s=t1 - t0, walks_s=time.perf_counter() - t1, total_s=time.perf_counter() - t0),
    study=sp.study,
    params={k: list(v) for k, v in sp.params.items()},
    conditions=list(sp.conditions),
    paper_choice=PAPER_CHOICE,
    findings=findings(rows),
  )
  files.write_json(os.path.join(out, "study.json"), doc)
  return doc


def _mean(rows, key):
  v = np.array([r[key] for r in rows], float)
  v = v[np.isfinite(v)]
  return float(v.mean()) if v.size else None


def findings(rows) -> dict:
  """The study's findings: the best grid points and the paper's choice, per condition."""
  out = {}
  for cond in sorted({r["condition"] for r in rows}):
    rs = [r for r in rows if r["condition"] == cond]
    steady = [r for r in rs if r["steady"]]
    entry = dict(points=len(rs), steady_points=len(steady))
    for key in ("mean_forward_N", "mean_backward_N"):
      cand = [r for r in steady if np.isfinite(r[key])]
      if cand:
        best = max(cand, key=lambda r: abs(r[key]))
        entry[f"best_{key}"] = {k: best[k] for k in best if k in PAPER_CHOICE or k in METRICS}
    paper = [r for r in rs if all(abs(r.get(k, PAPER_CHOICE[k]) - PAPER_CHOICE[k]) < 1e-6 for k in PAPER_CHOICE)]
    if paper:
      entry["paper_choice"] = {k: paper[0][k] for k in paper[0] if k in PAPER_CHOICE or k in METRICS}
    out[cond] = entry
  return out
