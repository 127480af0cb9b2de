"""A fair test of a designed phase-resetting curve: the curve against the paper's reset with its
best alpha and two smaller families, each searched at the same evaluation budget.

The reset is phi_ref <- phi_strike + alpha + g(e) (cpg.reset_curve), e the phase error at the heel
strike. The arms (ARMS) are families of g, each searched by CMA-ES from the paper's reset:
- alpha: g = 0 and alpha searched (1 gene). g = c is the same family: phi_strike + alpha + c
  depends on alpha + c only, so a constant curve is an alpha shift (tests/test_reset_trial.py);
- linear: g = gain e + c (2 genes), the smallest family the phase error enters;
- curve: g a periodic piecewise-linear curve through cpg.PRC_KNOTS knots, gain 0 (8 genes), so
  that the new phase is continuous in e on the circle (no jump at e = +-pi).
Every family contains the paper's reset (all genes 0), and the curve contains the alpha family.

The score is a reduced Fig. 3 on the strike clock (scoring.Protocol clock "strike"): pushes at
phases of the time since the left heel strike, which the reset does not move, from `starts`
snapshots on successive strides, the tolerance at each line the largest force before the first
fall; score = log(mean forward) + log(mean backward) over the lines. Every search of every arm and
seed runs in lockstep: each generation's candidates of all searches are scored in one batch
(lockstep). The bests are then scored on a held-out protocol (held_out: the phases halfway between,
the force grids with their midpoints, a longer settle, so other strides), and each arm is compared
with the alpha arm of the same seed by a paired bootstrap over the held-out lines (compare).
"""

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.base.constants import TWO_PI
from mjxwalk.core import biped, cpg
from mjxwalk.robot import gait
from mjxwalk.search import scoring

ARMS = {"alpha": 1, "linear": 2, "curve": cpg.PRC_KNOTS}  # genes per arm
HELD_OUT_SETTLE_S = 1.7  # s added to the held-out settle: its snapshots fall on other strides
BOOTSTRAP = 2000  # resamples of the held-out lines per interval


def changes(arm: str, genes, alpha0: float = 0.0) -> dict:
  """The CPG changes of an arm's gene vector (alpha0: the robot's own alpha, the alpha arm's start)."""
  g = np.asarray(genes, float)
  if arm not in ARMS:
    raise ValueError(f"arm {arm!r} is not allowed; allowed: {', '.join(ARMS)}")
  if g.shape != (ARMS[arm],):
    raise ValueError(f"arm {arm!r} takes {ARMS[arm]} genes, got shape {g.shape}")
  knots = lambda v: {f"prc_c{k}": float(x) for k, x in enumerate(np.broadcast_to(v, (cpg.PRC_KNOTS,)))}
  if arm == "alpha":
    return dict(alpha=alpha0 + float(g[0]), prc_gain=0.0, **knots(0.0))
  if arm == "linear":
    return dict(alpha=alpha0, prc_gain=float(g[0]), **knots(g[1]))
  return dict(alpha=alpha0, prc_gain=0.0, **knots(g))


def curve(ch: dict, e):
  """g(e) of a change set (changes), numpy, for e in [-pi, pi)."""
  c = np.array([ch[f"prc_c{k}"] for k in range(cpg.PRC_KNOTS)])
  u = (np.asarray(e, float) + np.pi) * (cpg.PRC_KNOTS / TWO_PI)
  i = np.floor(u).astype(int)
  f = u - i
  return ch["prc_gain"] * np.asarray(e, float) + (1 - f) * c[i % c.size] + f * c[(i + 1) % c.size]


def protocol(phases: int, starts: int, forward, backward, settle_s: float, after_s: float) -> scoring.Protocol:
  """The searched protocol: `phases` phases of the strike clock at (k + 1/4) 2 pi / phases (the
  held-out ones fall at k + 3/4: neither on the heel strike itself)."""
  return scoring.Protocol(
    phases=tuple((np.arange(phases) + 0.25) * TWO_PI / phases), forward=tuple(forward), backward=tuple(backward),
    settle_s=settle_s, after_s=after_s, clock="strike", starts=starts,
  )  # fmt: skip


def held_out(proto: scoring.Protocol) -> scoring.Protocol:
  """The check: phases halfway between the searched ones, each force grid with its midpoints, and a
  settle HELD_OUT_SETTLE_S longer (its snapshots are of later strides)."""
  mid = lambda f: tuple(sorted(set(f) | {(a + b) / 2 for a, b in zip(f[:-1], f[1:])}))
  step = TWO_PI / len(proto.phases)
  return dataclasses.replace(
    proto, phases=tuple(np.mod(np.asarray(proto.phases) + step / 2, TWO_PI)), forward=mid(proto.forward),
    backward=mid(proto.backward), settle_s=proto.settle_s + HELD_OUT_SETTLE_S,
  )  # fmt: skip


def evaluate(change_sets, proto: scoring.Protocol, chunk: int = 256, model: str = biped.DEFAULT_MODEL) -> dict:
  """The reduced Fig. 3 of each change set, reset on, in one batch (scoring.evaluate_gaits): per
  gait its lines' forward and backward tolerances (G, L) (NaN unvisited), visited, steady, the
  means and the score (-inf without a steady gait), and the cost."""
  with gait.on_host():
    m = biped.load_model(model)
    plist = [gait.model_params(m, model, reset=1.0, **ch) for ch in change_sets]
  ev = scoring.evaluate_gaits(plist, proto, chunk=chunk, name=model)
  score, mf, mb = scoring.both_ways(ev["forward"], ev["backward"], ev["visited"])
  score = np.where(ev["steady"], score, -np.inf)
  return dict(ev, score=score, mean_forward=mf, mean_backward=mb)


def lockstep(
  x0s, seeds, generations: int, population: int, evaluate_fn, sigma0: float = 0.3, done=(), on_generation=None
):
  """Several CMA-ES searches (evosax) run side by side, search i from x0s[i] with seeds[i], each
  generation's candidates of every search scored in one call: evaluate_fn(list of (population, D_i)
  arrays) -> (list of fitness arrays (minimised), list of lists of row dicts). Each search asks and
  tells exactly as scoring.cma_search would alone. done: rows of an earlier run (with search, gen,
  index, fitness) replayed without evaluating, a generation at a time. on_generation(rows) after
  each evaluated generation. Returns every row, each with search, gen, index, genes, fitness."""
  from evosax.algorithms import CMA_ES

  runs = []
  for x0, seed in zip(x0s, seeds):
    x0 = jnp.asarray(x0, jnp.float32)
    es = CMA_ES(population_size=population, solution=x0)
    params = es.default_params.replace(std_init=jnp.asarray(sigma0))
    key, k0 = jax.random.split(jax.random.PRNGKey(seed))
    runs.append([es, params, es.init(k0, x0, params), key])
  rows = list(done)
  for gen in range(generations):
    asked = []
    for r in runs:
      r[3], ka, kt = jax.random.split(r[3], 3)
      pop, r[2] = r[0].ask(ka, r[2], r[1])
      asked.append((pop, kt))
    old = [sorted((q for q in rows if q["gen"] == gen and q["search"] == i), key=lambda q: q["index"])
           for i in range(len(runs))]  # fmt: skip
    if all(len(o) == population for o in old):
      fitness = [np.array([q["fitness"] for q in o], float) for o in old]
    else:
      fitness, new = evaluate_fn([np.asarray(p, float) for p, _ in asked])
      fitness = [np.where(np.isfinite(f), f, scoring.FAILED_FITNESS) for f in fitness]
      rows = [q for q in rows if q["gen"] != gen]
      for i, ((pop, _), f, rs) in enumerate(zip(asked, fitness, new)):
        pn = np.asarray(pop, float)
        rows += [
          dict(q, search=i, gen=gen, index=j, genes=pn[j].tolist(), fitness=float(f[j])) for j, q in enumerate(rs)
        ]
      if on_generation is not None:
        on_generation(rows)
    for r, (pop, kt), f in zip(runs, asked, fitness):
      r[2], _ = r[0].tell(kt, pop, jnp.asarray(f, jnp.float32), r[2], r[1])
  return rows


def best_rows(rows, n_searches: int) -> list:
  """Each search's best row (the lowest fitness; the first on a tie)."""
  return [min((q for q in rows if q["search"] == i), key=lambda q: (q["fitness"], q["gen"], q["index"]))
          for i in range(n_searches)]  # fmt: skip


def _interval(draws):
  d = np.asarray(draws, float)
  d = d[np.isfinite(d)]
  return [float(np.percentile(d, 2.5)), float(np.percentile(d, 97.5))] if d.size else [float("nan")] * 2


def _lines(a: dict, b: dict):
  """The tolerances (forward a, backward a, forward b, backward b) on the lines both gaits visited."""
  both = np.asarray(a["visited"], bool) & np.asarray(b["visited"], bool)
  return tuple(np.asarray(g[k], float)[both] for g in (a, b) for k in ("forward", "backward"))


def _stats(fa, ba, fb, bb, k):
  """(score difference, forward ratio, backward ratio) of a against b on lines k."""
  lg = lambda x: np.log(max(float(x[k].mean()), 1e-3))
  return (
    lg(fa) + lg(ba) - lg(fb) - lg(bb),
    fa[k].mean() / max(fb[k].mean(), 1e-3),
    ba[k].mean() / max(bb[k].mean(), 1e-3),
  )


def compare(a: dict, b: dict, seed: int = 0, draws: int = BOOTSTRAP) -> dict:
  """Gait a against gait b on the same lines (each a dict of forward, backward (L,), visited (L,)):
  the difference of score (a log ratio of the tolerances' product) and the ratios of mean forward
  and mean backward tolerance, each with its paired bootstrap 95 % interval over the lines both
  visited (the same resampled lines for both gaits), and n the lines."""
  lines = _lines(a, b)
  n = lines[0].size
  if n == 0:
    nan = float("nan")
    return dict(n=0, score_difference=nan, score_ci95=[nan, nan], forward_ratio=nan, forward_ci95=[nan, nan],
                backward_ratio=nan, backward_ci95=[nan, nan])  # fmt: skip
  rng = np.random.default_rng(seed)
  boot = np.array([_stats(*lines, rng.integers(0, n, n)) for _ in range(draws)])
  point = _stats(*lines, np.arange(n))
  return dict(
    n=n, score_difference=float(point[0]), score_ci95=_interval(boot[:, 0]), forward_ratio=float(point[1]),
    forward_ci95=_interval(boot[:, 1]), backward_ratio=float(point[2]), backward_ci95=_interval(boot[:, 2]),
  )  # fmt: skip


def pooled(pairs, seed: int = 0, draws: int = BOOTSTRAP) -> dict:
  """compare's score difference averaged over several (a, b) pairs (one per seed): the arm's mean
  gain over the seeds, with two bootstrap intervals: score_ci95 resamples each pair's lines with
  the searches fixed (the lines' noise only); score_ci95_over_seeds resamples the seeds too, then
  each drawn seed's lines (the spread from search to search as well: with few seeds, rough)."""
  rng = np.random.default_rng(seed)
  lines = [_lines(a, b) for a, b in pairs]
  lines = [q for q in lines if q[0].size]
  nan = [float("nan")] * 2
  if not lines:
    return dict(seeds=0, score_difference=float("nan"), score_ci95=nan, score_ci95_over_seeds=nan, per_seed=[])
  per = [_stats(*q, np.arange(q[0].size))[0] for q in lines]
  one = lambda q: _stats(*q, rng.integers(0, q[0].size, q[0].size))[0]
  boot = [np.mean([one(q) for q in lines]) for _ in range(draws)]
  both = [np.mean([one(lines[k]) for k in rng.integers(0, len(lines), len(lines))]) for _ in range(draws)]
  return dict(seeds=len(lines), score_difference=float(np.mean(per)), score_ci95=_interval(boot),
              score_ci95_over_seeds=_interval(both) if len(lines) > 1 else nan, per_seed=per)  # fmt: skip
