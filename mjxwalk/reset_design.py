"""A designed phase-resetting curve: phi_ref <- phi_strike + alpha + g(e), g searched by CMA-ES.

g (cpg.reset_curve) is a gain on the phase error e plus a periodic piecewise-linear curve through
cpg.PRC_KNOTS knots; g = 0 is the paper's reset, gain 1 with a zero curve is no reset. A candidate
is scored by a reduced Fig. 3: every candidate's gait is settled, pushed at each phase with each
force of an ascending grid per direction, and each (phase, direction)'s tolerance is the largest
force before the first fall; the score is log(mean forward) + log(mean backward), so that both
directions count. Candidates run as a batch of gaits in one vmapped program, with the fast
preset's solver (SOLVER).
"""

import dataclasses
import functools

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk import biped, cpg, gait, rollout
from mjxwalk.constants import TWO_PI, strike_capacity

N_GENES = 1 + cpg.PRC_KNOTS  # gain, then the knots
# The search's solver: the fast preset's (spec.PRESETS["fast"]), whose outcomes match MuJoCo's
# default solver for 98.8 % of Fig. 3's cases (docs/performance.md). With the default one a batch
# runs as many solver iterations as its slowest member, and a falling robot takes all 100.
SOLVER = dict(iterations=2, ls_iterations=4)


@dataclasses.dataclass(frozen=True)
class Protocol:
  """The reduced Fig. 3 a candidate is scored on: phi_ref phases, ascending forward and backward
  force magnitudes (N), push duration (s), settle (s), walk after the push (s)."""

  phases: tuple = tuple(np.arange(8) * (TWO_PI / 8) + 0.2)
  forward: tuple = (4.0, 8.0, 12.0, 16.0, 20.0, 25.0, 30.0, 36.0)
  backward: tuple = (1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0, 12.0)
  duration_s: float = 0.1
  settle_s: float = 10.0
  after_s: float = 6.0


def curve_params(genes) -> dict:
  """The CPG changes (prc_gain, prc_c<k>) of a gene vector (N_GENES,)."""
  g = np.asarray(genes, float)
  return dict(prc_gain=float(g[0]), **{f"prc_c{k}": float(v) for k, v in enumerate(g[1:])})


def _candidate_params(genes, weights=None):
  """Stacked ControllerParams (G,) with reset on and each candidate's curve."""
  with gait.on_host():
    return gait.stack([gait.default_params("dmp", weights, reset=1.0, **curve_params(g)) for g in genes])


@functools.partial(jax.jit, static_argnames=("ix", "n_steps", "max_strikes"))
def _pushed(mx, ix, gp, cs, d, push, n_steps: int, max_strikes: int):
  """Whether each pushed case fell (everything batched, params included)."""
  run = lambda p, cs, d, pu: rollout.rollout(mx, ix, p, cs, d, pu, n_steps=n_steps, max_strikes=max_strikes)[0].fell
  return jax.vmap(run)(gp, cs, d, push)


def tolerances(fell, forces):
  """The monotone tolerance per row of fell (..., F) over ascending forces (F,): the largest force
  before the first fall (0 if the smallest falls)."""
  fell = np.asarray(fell, bool)
  first = np.where(fell.any(axis=-1), fell.argmax(axis=-1), fell.shape[-1])
  top = np.concatenate([[0.0], np.asarray(forces, float)])
  return top[first]


def evaluate(genes, proto: Protocol = Protocol(), chunk: int = 256, weights=None) -> dict:
  """The reduced Fig. 3 of each candidate curve (G, N_GENES): mean forward and backward tolerance
  over the visited phases (N), their per-phase values (G, P), visited (G, P), steady (G,) and the
  score (G,) (-inf where no steady gait or no visited phase)."""
  genes = np.atleast_2d(np.asarray(genes, float))
  n_g, phases = genes.shape[0], jnp.asarray(proto.phases, float)
  m = biped.load_model(**SOLVER)
  ix = biped.Index.of(m)
  gp = _candidate_params(genes, weights)
  plist = [jax.tree.map(lambda a, i=i: a[i], gp) for i in range(n_g)]
  mx, cs0, d0 = gait.gait_starts(m, plist)
  steps = lambda s: int(round(s / m.opt.timestep))
  ok, snap_cs, snap_d, visited, _, _ = gait.settle_gaits(
    mx, ix, gp, cs0, d0, phases, steps(proto.settle_s), steps(gait.SNAPSHOT_WINDOW_S)
  )
  forces = np.concatenate([np.asarray(proto.forward, float), -np.asarray(proto.backward, float)])
  n_p, n_f = phases.shape[0], forces.size
  gi, pi, fi = (a.ravel() for a in np.meshgrid(np.arange(n_g), np.arange(n_p), np.arange(n_f), indexing="ij"))
  t0 = np.asarray(snap_d.time)[gi, pi]
  fell = []
  for lo in range(0, gi.size, chunk):
    k = np.arange(lo, lo + chunk) % gi.size
    g_, p_ = gi[k], pi[k]
    cases = lambda tree: jax.tree.map(lambda a: jnp.asarray(np.asarray(a)[g_, p_]), tree)
    push = rollout.Push(
      force=jnp.asarray(forces[fi[k]]), t_start=jnp.asarray(t0[k]), duration=jnp.full(k.size, proto.duration_s)
    )
    pk = jax.tree.map(lambda a: a[jnp.asarray(g_)], gp)
    fell.append(
      np.asarray(
        _pushed(mx, ix, pk, cases(snap_cs), cases(snap_d), push, steps(proto.after_s), strike_capacity(proto.after_s))
      )
    )
  fell = np.concatenate(fell)[: gi.size].reshape(n_g, n_p, n_f)
  nf = len(proto.forward)
  fwd, bwd = tolerances(fell[..., :nf], proto.forward), tolerances(fell[..., nf:], proto.backward)
  vis = np.asarray(visited) & np.asarray(ok)[:, None]
  mean = lambda t: np.array([t[g][vis[g]].mean() if vis[g].any() else np.nan for g in range(n_g)])
  mf, mb = mean(fwd), mean(bwd)
  score = np.where(
    np.isfinite(mf) & np.isfinite(mb), np.log(np.maximum(mf, 1e-3)) + np.log(np.maximum(mb, 1e-3)), -np.inf
  )
  return dict(
    forward=np.where(vis, fwd, np.nan),
    backward=np.where(vis, bwd, np.nan),
    visited=vis,
    steady=np.asarray(ok),
    mean_forward=mf,
    mean_backward=mb,
    score=score,
  )


NO_RESET_GENES = np.concatenate([[1.0], np.zeros(cpg.PRC_KNOTS)])  # g(e) = e: no reset
PAPER_GENES = np.zeros(N_GENES)  # g = 0: the paper's reset
FAILED_FITNESS = 10.0  # the fitness (minimised) of a candidate without a steady gait


def held_out(proto: Protocol) -> Protocol:
  """The check protocol: phases halfway between the searched ones and forces between the searched
  grid's (each direction's grid and its midpoints)."""
  step = TWO_PI / len(proto.phases)
  mid = lambda f: tuple(sorted(set(f) | {(a + b) / 2 for a, b in zip(f[:-1], f[1:])}))
  return dataclasses.replace(
    proto,
    phases=tuple(np.mod(np.asarray(proto.phases) + step / 2, TWO_PI)),
    forward=mid(proto.forward),
    backward=mid(proto.backward),
  )


def search(
  generations: int,
  population: int,
  proto: Protocol = Protocol(),
  seed: int = 0,
  sigma0: float = 0.3,
  done=(),
  on_generation=None,
  chunk: int = 256,
  evaluate_fn=None,
):
  """CMA-ES (evosax) over the curve's genes from g = 0, maximising evaluate()'s score. `done`: rows
  of an earlier run (dicts with gen, genes, score...) replayed without evaluating, so that a resumed
  search continues where it stopped (ask and tell are deterministic in the seed). on_generation(rows)
  is called after each generation with its rows. evaluate_fn(genes (G, N_GENES)) -> dict like
  evaluate's (default: evaluate on proto). Returns every row."""
  from evosax.algorithms import CMA_ES

  es = CMA_ES(population_size=population, solution=jnp.zeros(N_GENES))
  params = es.default_params.replace(std_init=jnp.asarray(sigma0))
  key = jax.random.PRNGKey(seed)
  key, k0 = jax.random.split(key)
  state = es.init(k0, jnp.zeros(N_GENES), params)
  rows = list(done)
  for gen in range(generations):
    key, ka, kt = jax.random.split(key, 3)
    pop, state = es.ask(ka, state, params)
    pop_np = np.asarray(pop, float)
    old = [r for r in rows if r["gen"] == gen]
    if len(old) == population:
      scores = np.array([r["score"] for r in sorted(old, key=lambda r: r["index"])])
    else:
      ev = evaluate(pop_np, proto, chunk) if evaluate_fn is None else evaluate_fn(pop_np)
      scores = ev["score"]
      new = [
        dict(
          gen=gen,
          index=i,
          genes=pop_np[i].tolist(),
          mean_forward_N=float(ev["mean_forward"][i]),
          mean_backward_N=float(ev["mean_backward"][i]),
          score=float(scores[i]),
        )
        for i in range(population)
      ]
      rows = [r for r in rows if r["gen"] != gen] + new
      if on_generation is not None:
        on_generation(rows)
    fitness = jnp.asarray(np.where(np.isfinite(scores), -scores, FAILED_FITNESS), jnp.float32)
    state, _ = es.tell(kt, pop, fitness, state, params)
  return rows
