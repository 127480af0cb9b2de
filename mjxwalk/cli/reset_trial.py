"""`mjxwalk reset-trial --out DIR`: the designed resetting curve against the paper's reset with its
best alpha and a linear curve, at the same evaluation budget, several seeds, held out
(reset_trial.py): trial_rows.json (every candidate, resumable), trial.json and trial.png."""

import json
import os
import sys
import time

import numpy as np

from mjxwalk.base import files
from mjxwalk.cli.args import count, number_list, positive_float

ROWS = "trial_rows.json"
FORWARD = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 14.0)  # N, above every tolerance of the default robot
BACKWARD = (0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0)


def add_parser(sub):
  """The `reset-trial` subcommand on the parser's subparsers."""
  s = sub.add_parser(
    "reset-trial", help="a designed resetting curve against the best alpha and a linear curve, at equal budget"
  )
  s.add_argument("--out", required=True, metavar="DIR")
  s.add_argument("--arms", default="alpha,linear,curve", help="families of g searched (reset_trial.ARMS)")
  s.add_argument("--seeds", type=count("--seeds", 1, 64), default=1, help="CMA-ES seeds per arm")
  s.add_argument("--generations", type=count("--generations", 1, 1000), default=3)
  s.add_argument("--population", type=count("--population", 2, 4096), default=4)
  s.add_argument("--sigma", type=positive_float("--sigma"), default=0.3, help="CMA-ES's initial step, rad")
  s.add_argument("--phases", type=count("--phases", 2, 720), default=8, help="strike-clock phases per candidate")
  s.add_argument("--starts", type=count("--starts", 1, 64), default=1, help="snapshots per phase, one per stride")
  s.add_argument("--settle", type=positive_float("--settle"), default=10.0, help="s of walking before the pushes")
  s.add_argument("--after", type=positive_float("--after"), default=4.0, help="s a pushed case must walk on")
  s.add_argument("--forward", type=number_list("--forward", positive=True), default=list(FORWARD), help="N, ascending")
  s.add_argument("--backward", type=number_list("--backward", positive=True), default=list(BACKWARD), help="N")
  s.add_argument("--chunk", type=count("--chunk"), default=256, help="rollouts per batch")
  s.add_argument("--resume", action="store_true", help="continue the trial in DIR from its " + ROWS)
  s.add_argument("--figure-only", action="store_true", help="trial.png again from DIR/trial.json")
  s.add_argument("--reanalyse", action="store_true", help="the comparisons and trial.png again from DIR/trial.json's "
                 "held-out lines (no new runs)")  # fmt: skip
  s.add_argument("--quiet", action="store_true", help="no progress bar")
  s.add_argument("--force", action="store_true", help="run even past the size guard (docs/config.md)")
  s.set_defaults(fn=cmd_reset_trial)


def _check(a):
  """The arms, after checking them and the force grids (ValueError names the field)."""
  from mjxwalk.cycle import reset_trial

  arms = [x.strip() for x in a.arms.split(",") if x.strip()]
  bad = [x for x in arms if x not in reset_trial.ARMS]
  if bad or not arms or len(set(arms)) != len(arms):
    raise ValueError(f"--arms: {a.arms!r}: each of {', '.join(reset_trial.ARMS)} at most once, at least one")
  for name, forces in (("--forward", a.forward), ("--backward", a.backward)):
    if list(forces) != sorted(set(forces)):
      raise ValueError(f"{name}: {forces} must be ascending and distinct")
  return arms


def _open(a, ident):
  """The rows done so far (--resume), after checking DIR may take this run (files.resume_rows)."""
  return files.resume_rows(a.out, ROWS, ident, a.resume, "a trial")


def _say(doc):
  for arm, c in doc["pooled"].items():
    (lo, hi), (slo, shi) = c["score_ci95"], c.get("score_ci95_over_seeds", [float("nan")] * 2)
    print(f"{arm} against alpha: score {c['score_difference']:+.3f} [{lo:+.3f}, {hi:+.3f}] over {c['seeds']} seed(s),"
          f" seeds resampled too [{slo:+.3f}, {shi:+.3f}]")  # fmt: skip
  for g in doc["held_out"]:
    print(f"  {g['name']}: held out {g['mean_forward']:+.2f} / -{g['mean_backward']:.2f} N, score {g['score']:.3f}")


def _held(named, ev, i: int, top) -> dict:
  """Gait i's held-out result: its lines' tolerances, means, score and lines at the grids' tops."""
  name, arm, seed, ch = named
  vis, f, b = ev["visited"][i], ev["forward"][i], ev["backward"][i]
  return dict(
    name=name, arm=arm, seed=seed, changes=ch, score=float(ev["score"][i]), steady=bool(ev["steady"][i]),
    mean_forward=float(ev["mean_forward"][i]), mean_backward=float(ev["mean_backward"][i]),
    forward=f.tolist(), backward=b.tolist(), visited=vis.tolist(),
    lines_at_ceiling=int(np.sum(vis & ((f >= top[0]) | (b >= top[1])))),
  )  # fmt: skip


def _statistics(held, arms, seeds: int) -> dict:
  """The held-out comparisons: each arm against its seed's best alpha (per seed and pooled) and
  each best alpha against the paper's reset at the robot's alpha."""
  from mjxwalk.cycle import reset_trial

  by = {(h["arm"], h["seed"]): h for h in held}
  alphas = "alpha" in arms
  pairs = {arm: [(by[(arm, s)], by[("alpha", s)]) for s in range(seeds)] for arm in arms if arm != "alpha" and alphas}
  return dict(
    against_alpha={f"{arm} seed {s}": reset_trial.compare(p[0], p[1], seed=s) for arm, ps in pairs.items()
                   for s, p in enumerate(ps)},
    pooled={arm: reset_trial.pooled(ps) for arm, ps in pairs.items()},
    alpha_against_paper=[reset_trial.compare(by[("alpha", s)], by[("paper", -1)], seed=s)
                         for s in range(seeds) if alphas],
  )  # fmt: skip


def cmd_reset_trial(a):
  from tqdm import tqdm

  from mjxwalk.base import host
  from mjxwalk.cycle import reset_trial
  from mjxwalk.engine import guards
  from mjxwalk.plots import trial as plot

  if a.figure_only or a.reanalyse:
    try:
      with open(os.path.join(a.out, "trial.json"), encoding="utf-8") as f:
        doc = json.load(f)
      if a.reanalyse:
        doc.update(_statistics(doc["held_out"], doc["identity"]["arms"], doc["identity"]["seeds"]))
        files.write_json(os.path.join(a.out, "trial.json"), doc)
      plot.trial(doc, os.path.join(a.out, "trial.png"))
    except (OSError, ValueError, KeyError, TypeError) as e:
      flag = "--reanalyse" if a.reanalyse else "--figure-only"
      print(f"mjxwalk reset-trial: error: {flag}: {a.out}/trial.json: {e}", file=sys.stderr)
      return 2
    _say(doc)
    return 0
  try:
    arms = _check(a)
  except ValueError as e:
    print(f"mjxwalk reset-trial: error: {e}", file=sys.stderr)
    return 2
  searches = [(arm, s) for s in range(a.seeds) for arm in arms]
  batch = len(searches) * a.population
  lines = a.phases * a.starts
  big = max((("--population", a.population), ("--phases x --starts", lines)), key=lambda kv: kv[1])
  guards.run(
    "reset-trial", batch * lines * (len(a.forward) + len(a.backward)), batch, lines, a.chunk, big, force=a.force
  )
  proto = reset_trial.protocol(a.phases, a.starts, a.forward, a.backward, a.settle, a.after)
  ident = dict(arms=arms, seeds=a.seeds, generations=a.generations, population=a.population, sigma=a.sigma,
               phases=a.phases, starts=a.starts, settle=a.settle, after=a.after, forward=list(a.forward),
               backward=list(a.backward))  # fmt: skip
  try:
    done, before = _open(a, ident)
  except ValueError as e:
    print(f"mjxwalk reset-trial: error: {e}", file=sys.stderr)
    return 2
  t0 = time.time()
  bar = tqdm(total=a.generations, initial=len({r["gen"] for r in done}), desc="reset-trial", unit="gen",
             disable=a.quiet, file=sys.stderr)  # fmt: skip

  def evaluate_fn(pops):
    sets = [reset_trial.changes(arm, g) for (arm, _), pop in zip(searches, pops) for g in pop]
    ev = reset_trial.evaluate(sets, proto, a.chunk)
    out_f, out_r, k = [], [], 0
    for pop in pops:
      sl = slice(k, k + len(pop))
      k += len(pop)
      out_f.append(-ev["score"][sl])
      out_r.append([dict(mean_forward_N=float(f), mean_backward_N=float(b), score=float(s))
                    for f, b, s in zip(ev["mean_forward"][sl], ev["mean_backward"][sl], ev["score"][sl])])  # fmt: skip
    return out_f, out_r

  def save(rows):
    files.write_json(os.path.join(a.out, ROWS), dict(identity=ident, rows=rows, search_s=before + time.time() - t0))
    bar.update(len({r["gen"] for r in rows}) - bar.n)

  x0s = [np.zeros(reset_trial.ARMS[arm]) for arm, _ in searches]
  seeds = [100 * s + arms.index(arm) for arm, s in searches]  # each search its own draws
  rows = reset_trial.lockstep(x0s, seeds, a.generations, a.population, evaluate_fn, a.sigma, done, save)
  bar.close()
  t_search = before + time.time() - t0
  bests = reset_trial.best_rows(rows, len(searches))
  named = [(f"{arm} seed {s}", arm, s, reset_trial.changes(arm, b["genes"])) for (arm, s), b in zip(searches, bests)]
  named += [("paper's reset", "paper", -1, reset_trial.changes("alpha", [0.0])),
            ("no reset", "no_reset", -1, reset_trial.changes("linear", [1.0, 0.0]))]  # g = e: no reset  # fmt: skip
  check_proto = reset_trial.held_out(proto)
  ev = reset_trial.evaluate([n[3] for n in named], check_proto, a.chunk)
  held = [_held(n, ev, i, (check_proto.forward[-1], check_proto.backward[-1])) for i, n in enumerate(named)]
  doc = dict(
    identity=ident,
    protocol=dict(phases=list(proto.phases), starts=proto.starts, clock=proto.clock, settle_s=proto.settle_s,
                  after_s=proto.after_s, forward=list(proto.forward), backward=list(proto.backward)),
    held_out_protocol=dict(phases=list(check_proto.phases), settle_s=check_proto.settle_s,
                           forward=list(check_proto.forward), backward=list(check_proto.backward)),
    budget=dict(per_search=a.generations * a.population, searches=len(searches), candidates=len(rows)),
    searches=[dict(arm=arm, seed=s, best=b) for (arm, s), b in zip(searches, bests)],
    trace=[dict(search=r["search"], gen=r["gen"], index=r["index"], score=r["score"]) for r in rows],
    held_out=held,
    **_statistics(held, arms, a.seeds),
    device=host.device_name(), commit=host.git_revision(), search_s=t_search, seconds=before + time.time() - t0,
  )  # fmt: skip
  files.write_json(os.path.join(a.out, "trial.json"), doc)
  plot.trial(doc, os.path.join(a.out, "trial.png"))
  _say(doc)
  print(f"-> {a.out}")
  return 0
