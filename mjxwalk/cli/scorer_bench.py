"""`mjxwalk bench-scorer CONFIG --out DIR`: the calibration's scorers side by side in one run, on the
same candidates: the physics steps, pushes and seconds each spends per candidate, and how far its
tolerances, means, showcase outcomes and losses lie from the grid scorer's (bench.json, bench.png).

The candidates are the search's start (the config's [model] file and [params]) and draws around it
in the unit box of [search.axes] (normal, the config's sigma, clipped), seeded."""

import json
import os
import sys
import time

import numpy as np

from mjxwalk.base import files
from mjxwalk.cli.args import MODEL_HELP, count, robot


def add_parser(sub):
  """The `bench-scorer` subcommand on the parser's subparsers."""
  s = sub.add_parser("bench-scorer", help="the calibration's scorers side by side: cost and agreement per candidate")
  s.add_argument("config", help="a sweep config with a [search] table (sweeps/calibrate*.toml)")
  s.add_argument("--out", required=True, metavar="DIR")
  s.add_argument("--candidates", type=count("--candidates", 1, 4096), default=8, help="candidates scored by each")
  s.add_argument(
    "--scorers",
    default="grid,ladder,bisect,bisect-warm",
    help="comma-separated, the first the reference; bisect-warm starts each line from the median of the"
    " reference's tolerances over the other candidates (a search's previous generation)",
  )
  s.add_argument("--seed", type=count("--seed", 0), default=0)
  s.add_argument(
    "--model", "--robot", type=robot, default=None, help="the robot the candidates are drawn around: " + MODEL_HELP
  )
  s.add_argument("--chunk", type=count("--chunk"), default=256, help="slots (rollouts per batch)")
  s.add_argument(
    "--repeat", type=count("--repeat", 1, 10), default=1, help="runs of each scorer; seconds are the last's"
  )
  s.add_argument(
    "--from-search",
    metavar="DIR",
    help="instead: replay the first --generations of the search in DIR (run with CONFIG) with bisect and"
    " bisect-warm, each generation's guess from bisect's previous one (replay.json)",
  )
  s.add_argument("--generations", type=count("--generations", 2, 64), default=3, help="with --from-search")
  s.add_argument(
    "--oracle",
    action="store_true",
    help="also bisect-oracle: bisect-warm guessing each line's own tolerance from the reference, the fewest"
    " steps a bracketing scorer can spend on this protocol",
  )
  s.set_defaults(fn=cmd_bench_scorer)


def candidates(sp, n: int, seed: int, name: str) -> list:
  """n model-values dicts: the search's start, then draws around it (module docstring)."""
  from mjxwalk.robot import variants
  from mjxwalk.search import calibration

  axes = sp.search["axes"]
  x0 = calibration.encode(
    {**variants.shipped(name), **calibration.controller_defaults(), **calibration.fixed_values(sp)}, axes
  )
  rng = np.random.default_rng(seed)
  x = np.clip(x0 + sp.search["sigma"] * rng.standard_normal((n, x0.size)), 0.0, 1.0)
  x[0] = x0
  return calibration.decode(x, axes)


def loo_guess(ref: dict):
  """The "bisect-warm" scorer's guess per candidate for the bench: per line, the median of the
  reference scorer's tolerance over the other candidates that walk (in a search, the previous
  generation's median, calibration.line_guess; here candidates drawn from the same spread).
  (forward, backward), each (2n, phases), NaN where no other candidate walks."""
  import warnings

  ev, steady = ref["scored"], np.asarray(ref["steady"]) > 0
  n = steady.size
  out = []
  for key in ("forward", "backward"):
    t, g = ev[key][: 2 * n], np.full(ev[key][: 2 * n].shape, np.nan)
    with warnings.catch_warnings():
      warnings.simplefilter("ignore", RuntimeWarning)  # no other walking candidate at a phase
      for i in range(n):
        others = steady & (np.arange(n) != i)
        for c in (0, 1):
          g[c * n + i] = np.nanmedian(t[c * n : (c + 1) * n][others], axis=0) if others.any() else np.nan
    out.append(g)
  return out


def agreement(ref: dict, other: dict) -> dict:
  """How other's metrics (calibration.evaluate) lie from ref's, over the candidates that walk in
  ref (a candidate that does not scores 100 whatever its tolerances, and the bisection scorers
  skip its pushes): per-line tolerances (fraction equal, mean |difference|), the four means (max
  |difference|), the showcase outcomes (fraction equal); and over every candidate, the losses (max
  |difference|, Spearman rank correlation)."""
  from mjxwalk.search import calibration

  out, walk = {}, np.asarray(ref["steady"]) > 0
  rows = np.concatenate([walk, walk, np.zeros_like(walk)])  # the reset and no-reset gaits of each
  for d in ("forward", "backward"):
    a, b = ref["scored"][d], other["scored"][d]
    both = np.isfinite(a) & np.isfinite(b) & rows[: a.shape[0], None]
    out[f"{d}_lines"] = int(both.sum())
    out[f"{d}_equal"] = float((a[both] == b[both]).mean()) if both.any() else None
    out[f"{d}_mean_abs_diff_N"] = float(np.abs(a[both] - b[both]).mean()) if both.any() else None
  means = calibration.METRICS[:4]
  diffs = [np.abs(ref[k] - other[k])[walk] for k in means]
  out["means_max_abs_diff_N"] = float(np.nanmax(diffs)) if walk.any() else None
  shows = [k for k in calibration.METRICS if k.endswith("_fell")]
  out["showcases_equal"] = float(np.mean([ref[k][walk] == other[k][walk] for k in shows])) if walk.any() else None
  la, lb = calibration.loss_terms(ref)["loss"], calibration.loss_terms(other)["loss"]
  out["loss_max_abs_diff"] = float(np.max(np.abs(la - lb)))
  rank = lambda v: np.argsort(np.argsort(v))
  out["loss_spearman"] = float(np.corrcoef(rank(la), rank(lb))[0, 1]) if la.size > 2 else None
  out["losses"] = [float(x) for x in lb]
  out["walking_candidates"] = int(walk.sum())
  return out


def own_guess(ref: dict):
  """bisect-oracle's guess: each line's own tolerance in the reference, (forward, backward) (2n, phases)."""
  ev, n = ref["scored"], np.asarray(ref["steady"]).size
  return [np.asarray(ev[k][: 2 * n], float) for k in ("forward", "backward")]


def cmd_bench_scorer(a):
  from mjxwalk.base import host, spec
  from mjxwalk.base.axes import DEFAULT_MODEL
  from mjxwalk.plots import calibration as plot
  from mjxwalk.robot import gait
  from mjxwalk.search import calibration

  sp = spec.load(a.config)
  if not sp.search:
    raise spec.SpecError(f"{a.config}: [search] is missing (population, generations, axes)")
  scorers = [s.strip() for s in a.scorers.split(",") if s.strip()]
  bad = [s for s in scorers if s not in calibration.SCORERS]
  if scorers and (scorers[0] in calibration.WARM or a.oracle and scorers[0] != "grid"):
    print(
      f"mjxwalk bench-scorer: error: --scorers {a.scorers!r}: bisect-warm cannot be the reference (the first),"
      " nor bisect-relay, and with --oracle it must be grid: their guesses come from the reference's tolerances",
      file=sys.stderr,
    )
    return 2
  if bad or not scorers:
    print(
      f"mjxwalk bench-scorer: error: --scorers {a.scorers!r}: each must be one of {', '.join(calibration.SCORERS)}",
      file=sys.stderr,
    )
    return 2
  sp = gait.with_model(sp, spec.robot_file(a.model) if a.model else "")
  name = sp.model_file or DEFAULT_MODEL
  if a.from_search:
    return replay(a, sp, name)
  vals = candidates(sp, a.candidates, a.seed, name)
  proto, base = calibration.protocol(sp), calibration.fixed_values(sp)
  runs, metrics = {}, {}
  for s in scorers + (["bisect-oracle"] if a.oracle else []):
    walls = []
    for _ in range(a.repeat):
      t0 = time.perf_counter()
      guess = loo_guess(metrics[scorers[0]]) if s in calibration.WARM and metrics else None
      guess = own_guess(metrics[scorers[0]]) if s == "bisect-oracle" else guess
      scorer = "bisect-warm" if s == "bisect-oracle" else s
      mt = calibration.evaluate(vals, proto, base, a.chunk, name, scorer=scorer, guess=guess)
      walls.append(time.perf_counter() - t0)
    wall, c, n = walls[-1], mt["cost"], len(vals)
    runs[s] = dict(
      seconds=wall,
      seconds_each_run=walls,
      seconds_per_candidate=wall / n,
      env_steps_per_candidate=(c["settle_steps"] + c["case_steps"]) / n,
      slot_steps_per_candidate=(c["settle_steps"] + c["slot_steps"]) / n,
      pushes_per_candidate=c["pushes"] / n,
      cost=c,
    )
    metrics[s] = mt
    r = runs[s]
    per = f"{r['env_steps_per_candidate']:.3g} env-steps, {r['pushes_per_candidate']:.0f} rollouts"
    print(f"{s}: {wall:.1f} s; per candidate {per}")
  ref = scorers[0]
  scorers = list(runs)
  for s in scorers:
    r = runs[s]
    r["env_steps_ratio"] = runs[ref]["env_steps_per_candidate"] / r["env_steps_per_candidate"]
    r["slot_steps_ratio"] = runs[ref]["slot_steps_per_candidate"] / r["slot_steps_per_candidate"]
    r["seconds_ratio"] = runs[ref]["seconds"] / r["seconds"]
    r["agreement"] = agreement(metrics[ref], metrics[s])
  doc = dict(
    config=a.config,
    model=name,
    candidates=len(vals),
    seed=a.seed,
    chunk=a.chunk,
    device=host.device_name(),
    reference=ref,
    repeat=a.repeat,
    note="seconds: each scorer's last run; with repeat 1 they include its compiles (a search compiles once)",
    scorers=runs,
    values=vals,
    metrics={s: {k: [float(x) for x in metrics[s][k]] for k in calibration.METRICS} for s in scorers},
  )
  os.makedirs(a.out, exist_ok=True)
  files.write_json(os.path.join(a.out, "bench.json"), doc)
  plot.scorer_bench(doc, os.path.join(a.out, "bench.png"))
  print(
    json.dumps({s: {k: runs[s][k] for k in ("env_steps_ratio", "slot_steps_ratio", "seconds_ratio")} for s in scorers})
  )
  print(f"wrote {a.out}/bench.json, bench.png")
  return 0


def _cost(mt, n):
  c = mt["cost"]
  return dict(env_steps_per_candidate=(c["settle_steps"] + c["case_steps"]) / n, pushes_per_candidate=c["pushes"] / n)


def replay(a, sp, name) -> int:
  """`--from-search DIR`: a search's own candidates, generation by generation, scored by bisect
  and by bisect-warm side by side in one run, warm's guess for generation g the line medians
  (calibration.line_guess) of bisect's result for generation g - 1, as the search would have had
  them: the env-steps each spends per candidate from generation 1 on, and their agreement."""
  from mjxwalk.base import host
  from mjxwalk.cli.calibrate import TABLE, read_rows
  from mjxwalk.search import calibration

  try:
    rows = read_rows(os.path.join(a.from_search, TABLE), sp.search["axes"])
  except (OSError, ValueError) as e:
    print(f"mjxwalk bench-scorer: error: --from-search {a.from_search!r}: {e}", file=sys.stderr)
    return 2
  gens = sorted({r["gen"] for r in rows})[: a.generations]
  proto, base = calibration.protocol(sp), calibration.fixed_values(sp)
  out, prev, t0 = [], None, time.perf_counter()
  for g in gens:
    vals = [r["values"] for r in sorted((r for r in rows if r["gen"] == g), key=lambda r: r["index"])]
    n, cold = len(vals), calibration.evaluate(vals, proto, base, a.chunk, name, scorer="bisect")
    doc = dict(gen=g, candidates=n, walking=int((np.asarray(cold["steady"]) > 0).sum()), bisect=_cost(cold, n))
    guess = None if prev is None else calibration.line_guess(prev)
    if guess is not None:
      guess = [np.asarray(x, float).repeat(n, axis=0) for x in guess]
      warm = calibration.evaluate(vals, proto, base, a.chunk, name, scorer="bisect-warm", guess=guess)
      doc["bisect-warm"] = dict(_cost(warm, n), agreement=agreement(cold, warm))
    out.append(doc)
    prev = cold
    print(json.dumps({k: v for k, v in doc.items() if k != "bisect-warm"} | {"warm": doc.get("bisect-warm", {})}))
  warmed = [d for d in out if "bisect-warm" in d]
  steps = {s: sum(d[s]["env_steps_per_candidate"] * d["candidates"] for d in warmed) for s in ("bisect", "bisect-warm")}
  summary = dict(
    env_steps_ratio=steps["bisect"] / steps["bisect-warm"] if warmed else None,
    generations_compared=[d["gen"] for d in warmed],
  )
  doc = dict(
    config=a.config, search=a.from_search, model=name, chunk=a.chunk, device=host.device_name(),
    seconds=time.perf_counter() - t0, generations=out, summary=summary,
  )  # fmt: skip
  os.makedirs(a.out, exist_ok=True)
  files.write_json(os.path.join(a.out, "replay.json"), doc)
  print(json.dumps(summary))
  print(f"wrote {a.out}/replay.json")
  return 0
