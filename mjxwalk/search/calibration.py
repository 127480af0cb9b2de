"""Calibration: the model variant whose reduced Fig. 3 is the paper's, found by CMA-ES (evosax).

A candidate is a set of model values (variants.py) over a config's [search.axes], each axis
searched on [lo, hi] mapped to [0, 1]. It is scored on the config's reduced Fig. 3 (its [grid]'s
phases and ascending forces, scoring.evaluate_gaits; each tolerance the midpoint of the force
step that brackets it) with and without phase reset, plus the paper's two showcase pushes and an
unpushed walk; and walked unpushed at the robot's settings (paper.CHOICE: alpha = 0.8, whose
steps the paper measured). The loss (minimised):

  sum over (reset, no_reset) x (forward, backward) of ln(mean / paper's mean)^2   (means >= 0.05 N)
  + ln(forward max/min with reset / the paper's 9.1 / 2.2)^2
  + 0.25 ((d(forward argmax, 1.1 rad) / pi)^2 + (d(forward argmin, 2.7 rad) / pi)^2)
  + 0.5 per showcase outcome unlike the paper's: Fig. 4 (+6 N at 0.5 rad) and Fig. 5 (-2 N at
    2.0 rad) fall without reset and are tolerated with it (4 outcomes)
  + ln(step period at the robot's settings / 0.37 s)^2

where a candidate that does not walk at the robot's settings scores NO_ROBOT_GAIT for the period,
and one without a steady gait with or without reset (alpha = 0) scores NO_GAIT, above any walking
candidate's loss. The paper's 0.37 s is its robot's, measured with alpha = 0.8; the alpha = 0
gait's period is reported (period_s) but not scored. `search`
is the pure-ish part (a function of the config and an evaluate function); the command is the shell.
"""

import dataclasses
import math
import warnings

import numpy as np

from mjxwalk.base import paper, spec
from mjxwalk.base.constants import TWO_PI
from mjxwalk.core import biped, controller
from mjxwalk.robot import gait, variants
from mjxwalk.search import bisection, scoring

SHOWCASES = (("fig4", 0.5, 6.0), ("fig5", 2.0, -2.0))  # paper Figs. 4 and 5: (name, phase rad, force N)
PAPER_RATIO = 9.1 / 2.2  # Fig. 3: forward max / min with reset
PAPER_PEAK, PAPER_TROUGH = 1.1, 2.7  # rad: Fig. 3's forward max and min with reset
FLOOR_N = 0.05  # means below this count as this in the loss (a log of 0 has no gradient)
SOLVERS = dict(fast=scoring.SOLVER, default={})  # evaluate's solvers: the searches', MuJoCo's own
SCORERS = spec.SCORERS  # "grid" (scoring.py), and bisection.METHODS
WARM = ("bisect-warm", "bisect-relay")  # the scorers that start from the last generation's line medians
LOSS_VERSION = 4  # part of a search's identity: a folder scored by another loss is not resumed
NO_GAIT = 100.0  # the loss of a candidate without a steady gait (walking ones stay below it)
NO_ROBOT_GAIT = 2.0  # the period term of one that falls at the robot's settings (a period e^1.4 off)
ROBOT = {k: paper.CHOICE[k] for k in ("K0", "alpha", "anneal", "omega0")}  # the settings of the paper's 0.37 s
METRICS = (
  "reset_forward",
  "reset_backward",
  "no_reset_forward",
  "no_reset_backward",
  "forward_ratio",
  "peak_rad",
  "trough_rad",
  "fig4_reset_fell",
  "fig4_no_reset_fell",
  "fig5_reset_fell",
  "fig5_no_reset_fell",
  "period_s",
  "robot_period_s",
  "steady",
  "fig5_margin_N",
)


def protocol(sp) -> scoring.Protocol:
  """The reduced Fig. 3 of a config: its [grid] phases and forces, its first duration, its
  settle_s, and horizon_s as the walk after the push; the showcases as extra cases. A tolerance
  is the midpoint of the force step its threshold lies in: the largest tolerated force, which
  Fig. 3's 0.1 N grid gives, lies half a step below that on average on a coarse grid."""
  return scoring.Protocol(
    phases=tuple(sp.phases),
    forward=tuple(sp.forces["forward"]),
    backward=tuple(sp.forces["backward"]),
    duration_s=float(sp.durations[0]),
    settle_s=float(sp.settle_s),
    after_s=float(sp.horizon_s),
    extra=tuple((ph, f) for _, ph, f in SHOWCASES),
    midpoint=True,
  )


def decode(x, axes: dict) -> list:
  """Model values dicts of unit-box points x (N, K) over axes {name: (lo, hi)} (sorted names)."""
  names = sorted(axes)
  x = np.clip(np.atleast_2d(np.asarray(x, float)), 0.0, 1.0)
  return [{n: float(axes[n][0] + xi[k] * (axes[n][1] - axes[n][0])) for k, n in enumerate(names)} for xi in x]


def encode(values: dict, axes: dict):
  """The unit-box point (K,) of model values (clipped into the box)."""
  return np.array([np.clip((values[n] - axes[n][0]) / (axes[n][1] - axes[n][0]), 0.0, 1.0) for n in sorted(axes)])


def _circ(a, b):
  """|a - b| on the circle, rad."""
  return abs(math.remainder(a - b, TWO_PI))


def evaluate(
  values_list,
  proto: scoring.Protocol,
  base: dict = None,
  chunk: int = 256,
  name: str = biped.DEFAULT_MODEL,
  scorer: str = "grid",
  solver: str = "fast",
  guess=None,
):
  """The metrics (dict of (N,) arrays, METRICS) of each candidate's values over base: model
  values (spec.MODEL) build its variant, controller values (spec.PARAMS) its gaits; and "cost",
  the physics steps the scorer spent. scorer: SCORERS ("grid": every force of the grid pushed and
  walked for the whole horizon, scoring.evaluate_gaits; "bisect" or "ladder": each tolerance found
  by bisection or by climbing the grid, every push walked until it is decided,
  bisection.evaluate_gaits). solver: SOLVERS ("fast": the searches' scoring.SOLVER; "default":
  MuJoCo's own, as the paper-resolution sweeps run). guess: the bisection scorer's starting tolerances
  (bisection.evaluate_gaits), broadcast over the reset and the no-reset gaits (2n, phases)."""
  if scorer not in SCORERS:
    raise ValueError(f"scorer: {scorer!r} is not one of {', '.join(SCORERS)}")
  if solver not in SOLVERS:
    raise ValueError(f"solver: {solver!r} is not one of {', '.join(SOLVERS)}")
  split = [spec.SweepSpec.split({**(base or {}), **v}) for v in values_list]
  models = [variants.load(model, name, **SOLVERS[solver]) for _, model in split]
  n = len(models)
  robot = gait.robot_params(models[0]) if models else {}  # a robot card's gains, posture, DMPs ({}: the biped)
  weights = robot.pop("weights", None)
  with gait.on_host():
    plist = [gait.default_params("dmp", weights, **robot, reset=r, **ctrl) for r in (1.0, 0.0) for ctrl, _ in split]
    plist += [gait.default_params("dmp", weights, **robot, **{**ctrl, **ROBOT}) for ctrl, _ in split]  # unpushed only
  if scorer == "grid":
    ev = scoring.evaluate_gaits(plist, proto, models * 3, chunk, pushed=2 * n)
  else:
    groups = np.concatenate([np.arange(n), np.arange(n), np.full(n, -1)])  # a candidate scores only if both walk
    method = "bisect" if scorer in WARM else scorer  # its guess is the caller's (search: line_guess)
    ev = bisection.evaluate_gaits(
      plist, proto, models * 3, chunk, pushed=2 * n, method=method, guess=guess, groups=groups,
      relay=scorer == "bisect-relay",
    )  # fmt: skip
  out = {k: np.full(n, np.nan) for k in METRICS}
  mean = lambda key: scoring.phase_mean(ev[key], ev["visited"])
  fwd, bwd = mean("forward"), mean("backward")
  for c, cond in enumerate(("reset", "no_reset")):
    sl = slice(c * n, (c + 1) * n)
    out[f"{cond}_forward"], out[f"{cond}_backward"] = fwd[sl], -bwd[sl]
    for e, (tag, _, _) in enumerate(SHOWCASES):
      out[f"{tag}_{cond}_fell"] = ev["extra_fell"][sl, e].astype(float)
  ph = np.asarray(proto.phases)
  for i in range(n):
    t, v = ev["forward"][i], ev["visited"][i]
    if np.isfinite(np.where(v, t, np.nan)).any():
      tv = np.where(v, t, np.nan)
      lo = max(np.nanmin(tv), FLOOR_N)
      out["forward_ratio"][i] = np.nanmax(tv) / lo
      out["peak_rad"][i], out["trough_rad"][i] = ph[np.nanargmax(tv)], ph[np.nanargmin(tv)]
  near = np.flatnonzero(np.abs(ph - SHOWCASES[1][1]) < 0.05)  # Fig. 5's phase, where the grid has it
  if near.size:  # the backward push tolerated there with reset (the paper's -2 N needs 2 N or more)
    out["fig5_margin_N"] = np.where(ev["visited"][:n, near[0]], ev["backward"][:n, near[0]], np.nan)
  out["period_s"] = ev["period_s"][:n]
  out["robot_period_s"] = np.where(ev["steady"][2 * n :], ev["period_s"][2 * n :], np.nan)
  out["steady"] = (ev["steady"][:n] & ev["steady"][n : 2 * n]).astype(float)
  out["cost"], out["scored"] = ev["cost"], ev  # and the scorer's own result (tolerances per phase)
  return out


def line_guess(mt: dict):
  """The next generation's guess for the "bisect-warm" scorer from evaluate's metrics: per
  condition (reset, no reset), phase and direction, the median tolerance over the candidates that
  walk; (forward (2, P), backward (2, P)) in N, NaN where none walks; None if no candidate walks."""
  ev, steady = mt["scored"], np.asarray(mt["steady"]) > 0
  n = steady.size
  if not steady.any():
    return None
  with np.errstate(all="ignore"), warnings.catch_warnings():
    warnings.simplefilter("ignore", RuntimeWarning)  # an all-NaN phase: no guess there
    med = lambda t: np.stack([np.nanmedian(t[c * n : (c + 1) * n][steady], axis=0) for c in (0, 1)])
    return med(ev["forward"]), med(ev["backward"])


def loss_terms(mt: dict) -> dict:
  """The loss's terms (module docstring), each (N,), and "loss" their sum (NO_GAIT where the gait
  is not steady)."""
  lg = lambda a, ref: np.log(np.maximum(np.nan_to_num(np.abs(a), nan=0.0), FLOOR_N) / abs(ref)) ** 2
  t = {}
  for cond in ("reset", "no_reset"):
    for d in ("forward", "backward"):
      t[f"{cond}_{d}"] = lg(mt[f"{cond}_{d}"], paper.TOLERANCE[cond][d])
  t["ratio"] = np.log(np.maximum(np.nan_to_num(mt["forward_ratio"], nan=1.0), 1e-3) / PAPER_RATIO) ** 2
  d = lambda a, ref: np.array([_circ(x, ref) / math.pi if np.isfinite(x) else 1.0 for x in a]) ** 2
  t["phases"] = 0.25 * (d(mt["peak_rad"], PAPER_PEAK) + d(mt["trough_rad"], PAPER_TROUGH))
  wrong = sum(mt[f"{tag}_reset_fell"] + (1.0 - mt[f"{tag}_no_reset_fell"]) for tag, _, _ in SHOWCASES)
  t["showcases"] = 0.5 * wrong
  rp = np.asarray(mt["robot_period_s"], float)
  with np.errstate(invalid="ignore", divide="ignore"):
    t["period"] = np.where(np.isfinite(rp), np.log(rp / paper.GAIT["period_s"]) ** 2, NO_ROBOT_GAIT)
  total = sum(t.values())
  t["loss"] = np.where(mt["steady"] > 0, np.minimum(total, NO_GAIT), NO_GAIT)
  return t


def search(
  sp, done=(), on_generation=None, evaluate_fn=None, chunk: int = 256, name: str = "", spent: dict = None, final=None,
  warm: dict = None,
):  # fmt: skip
  """CMA-ES over sp.search's axes from the shipped model's values (clipped into the box),
  minimising the loss of each candidate's reduced Fig. 3 (evaluate on protocol(sp), over the
  config's fixed [model] values). evaluate_fn(values_list) -> metrics dict replaces evaluate.
  Rows: gen, index, genes, the values, the metrics, the loss terms (loss_<term>, loss_loss the
  sum), fitness. Resumes from done. spent: a dict the scorer's cost (evaluate's "cost") is added
  into, over the candidates this call evaluates. final: given the search distribution at its end
  (scoring.cma_search). warm: the "bisect-warm" scorer's state, {"guess": line_guess of the last
  evaluated generation, as lists}, read before and updated after each generation (a resumed
  search passes the one its last run saved)."""
  axes, s = sp.search["axes"], sp.search
  warm = {} if warm is None else warm
  name = name or sp.model_file or biped.DEFAULT_MODEL
  base = fixed_values(sp)
  x0 = encode(start_values(sp, name), axes)
  score = scorer_fn(protocol(sp), base, chunk, name, s["scorer"], warm, spent, evaluate_fn)
  fitness_of = lambda pop: score(decode(pop, axes))
  return scoring.cma_search(
    x0, s["generations"], s["population"], fitness_of, s["seed"], s["sigma"], done, on_generation, final
  )


def scorer_fn(proto, base, chunk, name, scorer, warm=None, spent=None, evaluate_fn=None):
  """fitness(values_list) -> (loss (N,), rows: a dict per candidate with values, the metrics and
  the loss terms as loss_<term>): evaluate (or evaluate_fn(values_list) -> metrics) on proto.
  warm: the "bisect-warm" scorer's state ({"guess": line_guess of the last batch, as lists}), read
  before and updated after each call. spent: a dict the scorer's cost is added into."""
  warm = {} if warm is None else warm

  def fitness(vals):
    if evaluate_fn is not None:
      mt = evaluate_fn(vals)
    else:
      g = warm.get("guess") if scorer in WARM else None
      guess = None if g is None else [np.asarray(a, float).repeat(len(vals), axis=0) for a in g]
      mt = evaluate(vals, proto, base, chunk, name, scorer, guess=guess)
      if scorer in WARM and (new := line_guess(mt)) is not None:
        warm["guess"] = [[[None if np.isnan(x) else float(x) for x in row] for row in a] for a in new]
    terms = loss_terms(mt)
    for k, v in (mt.get("cost") or {}).items() if spent is not None else ():
      spent[k] = spent.get(k, 0) + v
    rows = [
      dict(values=vals[i], **{k: float(mt[k][i]) for k in METRICS}, **{f"loss_{k}": float(terms[k][i]) for k in terms})
      for i in range(len(vals))
    ]
    return terms["loss"], rows

  return fitness


def distribution(final: dict, axes: dict) -> dict:
  """The search's last distribution in the unit box (scoring.cma_search's final): its mean as
  values, each axis's standard deviation as a share of its box (std * sqrt(C_ii)), and the
  correlation matrix of the axes (sorted names), rounded."""
  names, c = sorted(axes), np.asarray(final["C"], float)
  sd = np.sqrt(np.diag(c))
  corr = c / np.outer(sd, sd)
  return dict(
    axes=names,
    mean=decode(final["mean"], axes)[0],
    std_of_box=dict(zip(names, (final["std"] * sd).round(4).tolist())),
    correlation=corr.round(3).tolist(),
  )


def rescore(
  rows,
  k: int,
  proto,
  base=None,
  chunk: int = 256,
  name: str = "",
  pad_to: int = 1,
  shift: float = 0.05,
  scorer="grid",
  solver: str = "fast",
):
  """The k best walking rows (by fitness) scored again with every grid phase `shift` rad later, in
  one batch padded with copies of the first to a multiple of pad_to. A push near its threshold can
  go either way with the smallest change (the same cases in the same program give the same
  outcomes, bit for bit), so the best of many scores is partly luck; a second sample of the phase
  axis tells a robust candidate from a lucky one. solver (evaluate's): "default" scores them with
  MuJoCo's own solver, which the paper-resolution sweeps use, so that a candidate whose gait
  exists only under the searches' fast solver ranks last. Returns a dict per row (gen, index, fitness,
  rescored: the new loss, mean_loss: the two losses' mean, and the new metrics), ranked by
  mean_loss."""
  top = sorted((r for r in rows if r["fitness"] < NO_GAIT), key=lambda r: r["fitness"])[:k]
  if not top:
    return []
  vals = [r["values"] for r in top]
  proto = shifted(proto, shift)
  mt = evaluate(
    vals + [vals[0]] * (-len(vals) % pad_to), proto, base, chunk, name or biped.DEFAULT_MODEL, scorer, solver
  )
  new = loss_terms(mt)["loss"]
  out = [
    dict(
      gen=r["gen"],
      index=r["index"],
      fitness=r["fitness"],
      rescored=float(new[i]),
      mean_loss=0.5 * (r["fitness"] + float(new[i])),
      **{m: float(mt[m][i]) for m in METRICS},
    )
    for i, r in enumerate(top)
  ]
  return sorted(out, key=lambda d: d["mean_loss"])


def start_values(sp, name: str) -> dict:
  """A search's start: the model's shipped values, the controller's defaults and the config's
  fixed values, of every axis (the search clips them into its box)."""
  return {**variants.shipped(name), **controller_defaults(), **fixed_values(sp)}


def shifted(proto, shift: float):
  """proto with every grid phase `shift` rad later (a second sample of the phase axis)."""
  return dataclasses.replace(proto, phases=tuple(p + shift for p in proto.phases))


def fixed_values(sp) -> dict:
  """The config's fixed [model] and [params] values (each axis's first), under the searched ones."""
  return {k: v[0] for k, v in {**sp.params, **sp.model}.items()}


def controller_defaults() -> dict:
  """The default value of each controller axis a search may take (spec.PARAMS)."""
  p = controller.make_params(generator="pattern")
  return {k: controller.axis_value(p, k) for k in spec.PARAMS}


def sensitivity(best: dict, axes: dict, proto, base=None, step=0.1, chunk=256, name="", pad_to: int = 1, scorer="grid"):
  """One-at-a-time sensitivity around best (model values): each axis moved by -step and +step of
  its range (clipped). Returns (rows: axis, value, each metric and the loss, the best's row). The
  batch is padded with copies of best to a multiple of pad_to (the search's population: its
  programs are compiled for that many candidates already)."""
  cands, labels = [dict(best)], [("best", best[sorted(axes)[0]])]
  for n in sorted(axes):
    for sgn in (-1.0, 1.0):
      v = float(np.clip(best[n] + sgn * step * (axes[n][1] - axes[n][0]), *axes[n]))
      cands.append(dict(best, **{n: v}))
      labels.append((n, v))
  n = len(cands)
  mt = evaluate(cands + [dict(best)] * (-n % pad_to), proto, base, chunk, name or biped.DEFAULT_MODEL, scorer)
  terms = loss_terms(mt)
  rows = [
    dict(axis=a, value=v, **{k: float(mt[k][i]) for k in METRICS}, loss=float(terms["loss"][i]))
    for i, (a, v) in enumerate(labels)
  ]
  return rows[1:], rows[0]


def slices(best: dict, axes: dict, proto, base=None, k: int = 6, chunk=256, name="", pad_to: int = 1, scorer="grid"):
  """The loss along each axis through best (model values): the axis at k values evenly over its
  box, the others held at best's (a slice, not a profile: nothing is re-optimised). Returns rows:
  axis, value, each metric and the loss. Padded as sensitivity is."""
  cands, labels = [], []
  for n in sorted(axes):
    for v in np.linspace(*axes[n], k):
      cands.append(dict(best, **{n: float(v)}))
      labels.append((n, float(v)))
  mt = evaluate(cands + [dict(best)] * (-len(cands) % pad_to), proto, base, chunk, name or biped.DEFAULT_MODEL, scorer)
  terms = loss_terms(mt)
  return [
    dict(axis=a, value=v, **{m: float(mt[m][i]) for m in METRICS}, loss=float(terms["loss"][i]))
    for i, (a, v) in enumerate(labels)
  ]
