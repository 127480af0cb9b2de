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

import numpy as np

from mjxwalk.base.constants import TWO_PI
from mjxwalk.core import biped, cpg
from mjxwalk.robot import gait
from mjxwalk.search import scoring
from mjxwalk.search.scoring import FAILED_FITNESS, SOLVER, Protocol, tolerances  # noqa: F401 (this module's API)

N_GENES = 1 + cpg.PRC_KNOTS  # gain, then the knots


def curve_params(genes) -> dict:
  """The CPG changes (prc_gain, prc_c<k>) of a gene vector (N_GENES,)."""
  g = np.asarray(genes, float)
  return dict(prc_gain=float(g[0]), **{f"prc_c{k}": float(v) for k, v in enumerate(g[1:])})


def evaluate(genes, proto: Protocol = None, chunk: int = 256, weights=None, model: str = biped.DEFAULT_MODEL) -> dict:
  """The reduced Fig. 3 of each candidate curve (G, N_GENES) with reset on (scoring.evaluate_gaits):
  mean forward and backward tolerance over the visited phases (N), their per-phase values (G, P),
  visited (G, P), steady (G,) and the score log(mean forward) + log(mean backward) (G,) (-inf
  where no steady gait or no visited phase)."""
  genes, proto = np.atleast_2d(np.asarray(genes, float)), proto or Protocol()
  with gait.on_host():
    m = biped.load_model(model)
    plist = [gait.model_params(m, model, "dmp", weights, reset=1.0, **curve_params(g)) for g in genes]
  ev = scoring.evaluate_gaits(plist, proto, chunk=chunk, name=model)
  score, mf, mb = scoring.both_ways(ev["forward"], ev["backward"], ev["visited"])
  score = np.where(ev["steady"], score, -np.inf)
  return dict(
    forward=ev["forward"],
    backward=ev["backward"],
    visited=ev["visited"],
    steady=ev["steady"],
    mean_forward=mf,
    mean_backward=mb,
    score=score,
  )


NO_RESET_GENES = np.concatenate([[1.0], np.zeros(cpg.PRC_KNOTS)])  # g(e) = e: no reset
PAPER_GENES = np.zeros(N_GENES)  # g = 0: the paper's reset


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
  proto: Protocol = None,
  seed: int = 0,
  sigma0: float = 0.3,
  done=(),
  on_generation=None,
  chunk: int = 256,
  evaluate_fn=None,
):
  """CMA-ES (scoring.cma_search) over the curve's genes from g = 0, maximising evaluate()'s score.
  `done`: rows of an earlier run (dicts with gen, index, genes, score...) replayed without
  evaluating; on_generation(rows) is called after each generation; evaluate_fn(genes (G, N_GENES))
  -> dict like evaluate's (default: evaluate on proto). Returns every row."""

  proto = proto or Protocol()

  def fitness_of(pop):
    ev = evaluate(pop, proto, chunk) if evaluate_fn is None else evaluate_fn(pop)
    rows = [
      dict(mean_forward_N=float(ev["mean_forward"][i]), mean_backward_N=float(ev["mean_backward"][i]), score=float(sc))
      for i, sc in enumerate(ev["score"])
    ]
    return -np.asarray(ev["score"], float), rows

  replay = [dict(r, fitness=-r["score"] if np.isfinite(r["score"]) else FAILED_FITNESS) for r in done]
  return scoring.cma_search(np.zeros(N_GENES), generations, population, fitness_of, seed, sigma0, replay, on_generation)
