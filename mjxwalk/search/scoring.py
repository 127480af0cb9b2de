"""Reduced Fig. 3 scoring for searches: many candidate gaits settled and pushed in one vmapped
program, and the CMA-ES loop (evosax) the searches share (reset_design, calibration).

A candidate gait is a controller parameter set and, optionally, a model variant (variants.py).
Every gait is settled (gait.settle_gaits), then pushed from its snapshot at each phase with each
force of an ascending grid per direction; each (phase, direction)'s tolerance is the largest force
before the first fall. Named extra cases (a phase and a signed force, e.g. the paper's Fig. 4
push) and one unpushed walk per gait (its step period, from the first phase it visits) run in
the same batches. Searches run with the fast preset's solver (SOLVER).
"""

import dataclasses
import functools

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.base import host
from mjxwalk.base.constants import TWO_PI, strike_capacity
from mjxwalk.core import biped, rollout
from mjxwalk.robot import gait, variants

# The searches' solver: the fast preset's (spec.PRESETS["fast"]), whose outcomes match MuJoCo's
# default solver for 98.8 % of Fig. 3's cases (docs/performance.md). With the default one a batch
# runs as many solver iterations as its slowest member, and a falling robot takes all 100.
SOLVER = dict(iterations=2, ls_iterations=4)
FAILED_FITNESS = 10.0  # the fitness (minimised) of a candidate that cannot be scored


@dataclasses.dataclass(frozen=True)
class Protocol:
  """The reduced Fig. 3 a candidate is scored on: phi_ref phases, ascending forward and backward
  force magnitudes (N), push duration (s), settle (s), walk after the push (s), extra cases
  ((phase rad, signed force N), ...), and whether a tolerance is the midpoint between the largest
  force tolerated and the first that fell (an estimate of the threshold a coarse grid brackets)
  rather than the largest tolerated (a bound below it). clock: "phi_ref" (the phases are phi_ref's)
  or "strike" (each phase is the time since the left heel strike as a share of the stride, times
  2 pi: a clock the reset itself does not move), with `starts` snapshots per phase on successive
  strides; a gait's tolerances then run over phases x starts (phase-major, see entries)."""

  phases: tuple = tuple(np.arange(8) * (TWO_PI / 8) + 0.2)
  forward: tuple = (4.0, 8.0, 12.0, 16.0, 20.0, 25.0, 30.0, 36.0)
  backward: tuple = (1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0, 12.0)
  duration_s: float = 0.1
  settle_s: float = 10.0
  after_s: float = 6.0
  extra: tuple = ()
  midpoint: bool = False
  clock: str = "phi_ref"
  starts: int = 1


CLOCKS = ("phi_ref", "strike")


def n_lines(proto: Protocol) -> int:
  """The pushed snapshots per gait and direction: phases, times starts on the strike clock."""
  return len(proto.phases) * (proto.starts if proto.clock == "strike" else 1)


def entries(proto: Protocol):
  """The snapshot entries of a protocol: (phases (N,), strides (N,) int or None, window s). On the
  strike clock each phase is taken on `starts` successive strides (entry p * starts + s), with a
  window of starts + 2 strides of the slowest gait; extra cases take stride 0."""
  if proto.clock not in CLOCKS:
    raise ValueError(f"clock {proto.clock!r} is not allowed; allowed: {', '.join(CLOCKS)}")
  if proto.clock == "phi_ref":
    return np.asarray(tuple(proto.phases) + tuple(p for p, _ in proto.extra), float), None, gait.SNAPSHOT_WINDOW_S
  ph = np.repeat(np.asarray(proto.phases, float), proto.starts)
  st = np.tile(np.arange(proto.starts), len(proto.phases))
  ph, st = np.r_[ph, [p for p, _ in proto.extra]], np.r_[st, np.zeros(len(proto.extra), int)]
  return ph, st.astype(np.int32), (proto.starts + 2) * gait.SNAPSHOT_WINDOW_S


@functools.partial(jax.jit, static_argnames=("ix", "n_steps", "max_strikes"))
def pushed_cases(mx, ix, gp, v, cs, d, push, n_steps: int, max_strikes: int):
  """(fell, strike times (S,), strike hip x (S,)) of each pushed case, everything batched (model
  values v included)."""

  def run(p, v, cs, d, pu):
    sm = rollout.rollout(variants.model_of(mx, v), ix, p, cs, d, pu, n_steps=n_steps, max_strikes=max_strikes)[0]
    return sm.fell, sm.strike_t, sm.strike_x

  return jax.vmap(run)(gp, v, cs, d, push)


def tolerances(fell, forces, midpoint: bool = False):
  """The monotone tolerance per row of fell (..., F) over ascending forces (F,): the largest force
  before the first fall (0 if the smallest falls); with midpoint, halfway between it and the first
  force that fell (the largest force where none fell: the grid's top bounds it)."""
  fell = np.asarray(fell, bool)
  first = np.where(fell.any(axis=-1), fell.argmax(axis=-1), fell.shape[-1])
  top = np.concatenate([[0.0], np.asarray(forces, float)])
  if not midpoint:
    return top[first]
  above = np.concatenate([np.asarray(forces, float), [forces[-1]]])
  return 0.5 * (top[first] + above[first])


def step_period(strike_t) -> float:
  """Median time between heel strikes (s) of a record (NaN past the last), its first strike left
  out; NaN for fewer than 3 strikes."""
  t = np.asarray(strike_t, float)
  t = t[np.isfinite(t)]
  return float(np.median(np.diff(t[1:]))) if t.size >= 3 else float("nan")


def settled(plist, proto: Protocol, models=None, name: str = biped.DEFAULT_MODEL):
  """Every gait of plist walked to its steady gait and snapshotted at the protocol's phases, then
  its extra cases' (gait.settle_gaits, on the shipped `name` with SOLVER or each gait's variant):
  (MuJoCo model, Index, stacked params, mjx model, seconds -> steps, settle_gaits's outputs)."""
  m = biped.load_model(name, **SOLVER) if models is None else models[0]
  ix = biped.Index.of(m)
  phases, strides, window_s = entries(proto)
  with gait.on_host():
    gp = gait.stack(plist)
  mx, cs0, d0 = gait.gait_starts(m, plist, models)
  steps = lambda s: int(round(s / m.opt.timestep))
  out = gait.settle_gaits(
    mx, ix, gp, cs0, d0, jnp.asarray(phases, float), steps(proto.settle_s), steps(window_s),
    strides=None if strides is None else jnp.asarray(strides),
  )  # fmt: skip
  return m, ix, gp, mx, steps, out


def evaluate_gaits(
  plist, proto: Protocol, models=None, chunk: int = 256, name: str = biped.DEFAULT_MODEL, pushed: int = None
) -> dict:
  """The reduced Fig. 3 of each gait (G,): plist its ControllerParams, models its MuJoCo model
  variants (or None: the shipped `name` with SOLVER for all). Returns forward and backward
  tolerances (G, P) (NaN where unvisited), visited (G, P), steady (G,), extra_fell (G, E),
  period_s (G,) of the unpushed walk, and cost (the physics steps spent, as
  bisection.evaluate_gaits counts them). pushed: only the first `pushed` gaits are pushed (the
  others are settled and walked unpushed only: their tolerances NaN, their extra cases True)."""
  m, ix, gp, mx, steps, (ok, snap_cs, snap_d, visited, _, _) = settled(plist, proto, models, name)
  n_g = len(plist)
  forces = np.concatenate([np.asarray(proto.forward, float), -np.asarray(proto.backward, float)])
  n_p, n_f = n_lines(proto), forces.size
  n_u = n_g if pushed is None else int(pushed)  # the pushed gaits: the first n_u
  gi, pi, fi = (a.ravel() for a in np.meshgrid(np.arange(n_u), np.arange(n_p), np.arange(n_f), indexing="ij"))
  force = forces[fi]
  for e, (_, f) in enumerate(proto.extra):  # extra cases, then one unpushed walk per gait
    gi, pi, force = np.r_[gi, np.arange(n_u)], np.r_[pi, np.full(n_u, n_p + e)], np.r_[force, np.full(n_u, f)]
  walk_from = np.asarray(visited).argmax(axis=1)  # the first phase each gait visits (0 if none)
  gi, pi, force = np.r_[gi, np.arange(n_g)], np.r_[pi, walk_from], np.r_[force, np.zeros(n_g)]
  t0 = np.asarray(snap_d.time)[gi, pi]
  mv = variants.values_at(mx, slice(None))
  fell, strikes = [], []
  chunk = host.batch_slots(chunk)  # on the CPU, batches XLA's runtime runs (host.CPU_MAX_SLOTS)
  for lo in range(0, gi.size, chunk):
    k = np.arange(lo, lo + chunk) % gi.size
    g_, p_ = jnp.asarray(gi[k]), jnp.asarray(pi[k])
    cases = lambda tree: jax.tree.map(lambda a: a[g_, p_], tree)
    push = rollout.Push(
      force=jnp.asarray(force[k]), t_start=jnp.asarray(t0[k]), duration=jnp.full(k.size, proto.duration_s)
    )
    per_gait = lambda tree: jax.tree.map(lambda a: a[g_], tree)
    f_, s_, _ = pushed_cases(
      mx,
      ix,
      per_gait(gp),
      per_gait(mv),
      cases(snap_cs),
      cases(snap_d),
      push,
      steps(proto.after_s),
      strike_capacity(proto.after_s),
    )
    fell.append(np.asarray(f_))
    strikes.append(np.asarray(s_))
  fell, strikes = np.concatenate(fell)[: gi.size], np.concatenate(strikes)[: gi.size]
  grid = np.ones((n_g, n_p, n_f), bool)
  grid[:n_u] = fell[: n_u * n_p * n_f].reshape(n_u, n_p, n_f)
  n_e = len(proto.extra)
  extra = np.ones((n_g, n_e), bool)
  extra[:n_u] = fell[n_u * n_p * n_f : n_u * (n_p * n_f + n_e)].reshape(n_e, n_u).T
  walk_fell, walk_strikes = fell[-n_g:], strikes[-n_g:]
  nf = len(proto.forward)
  vis = np.asarray(visited)[:, :n_p] & np.asarray(ok)[:, None]
  vis[n_u:] = False
  fwd = tolerances(grid[..., :nf], proto.forward, proto.midpoint)
  bwd = tolerances(grid[..., nf:], proto.backward, proto.midpoint)
  cost = dict(
    settle_steps=n_g * (steps(proto.settle_s) + steps(entries(proto)[2])),
    case_steps=gi.size * steps(proto.after_s),  # every rollout runs the whole walk after its push
    slot_steps=-(-gi.size // chunk) * chunk * steps(proto.after_s),
    pushes=int(gi.size),
  )
  return dict(
    forward=np.where(vis, fwd, np.nan),
    backward=np.where(vis, bwd, np.nan),
    visited=vis,
    steady=np.asarray(ok) & ~walk_fell,
    extra_fell=np.where(np.asarray(visited)[:, n_p:], extra, True),  # an unvisited phase: no such push
    period_s=np.array([step_period(s) for s in walk_strikes]),
    cost=cost,
  )


def both_ways(forward, backward, visited):
  """(score, mean forward, mean backward) per row: log(mean forward) + log(mean backward) over the
  visited lines (each mean floored at 1e-3 N), -inf where a row has none, so neither direction is
  traded away."""
  mf, mb = phase_mean(forward, visited), phase_mean(backward, visited)
  ok = np.isfinite(mf) & np.isfinite(mb)
  return np.where(ok, np.log(np.maximum(mf, 1e-3)) + np.log(np.maximum(mb, 1e-3)), -np.inf), mf, mb


def phase_mean(tol, visited):
  """Mean of each row of tol (G, P) over its visited phases (NaN where none)."""
  return np.array([t[v].mean() if v.any() else np.nan for t, v in zip(tol, visited)])


def cma_search(
  x0,
  generations: int,
  population: int,
  evaluate_fn,
  seed: int = 0,
  sigma0: float = 0.3,
  done=(),
  on_generation=None,
  final: dict = None,
):
  """CMA-ES (evosax) minimising evaluate_fn(pop (N, D)) -> (fitness (N,), rows: a dict per member)
  from x0 (D,). `done`: rows of an earlier run (each with "gen", "index" and "fitness") replayed
  without evaluating, so that a resumed search continues where it stopped (ask and tell are
  deterministic in the seed). on_generation(rows) is called after each evaluated generation with
  every row so far. final: a dict given the search distribution's last mean (D,), step size and
  covariance C (D, D) (evosax's state after the last tell). Returns every row, each with gen,
  index, genes and fitness added."""
  from evosax.algorithms import CMA_ES

  x0 = jnp.asarray(x0, jnp.float32)
  es = CMA_ES(population_size=population, solution=x0)
  params = es.default_params.replace(std_init=jnp.asarray(sigma0))
  key = jax.random.PRNGKey(seed)
  key, k0 = jax.random.split(key)
  state = es.init(k0, x0, params)
  rows = list(done)
  for gen in range(generations):
    key, ka, kt = jax.random.split(key, 3)
    pop, state = es.ask(ka, state, params)
    pop_np = np.asarray(pop, float)
    old = sorted((r for r in rows if r["gen"] == gen), key=lambda r: r["index"])
    if len(old) == population:
      fitness = np.array([r["fitness"] for r in old], float)
    else:
      fitness, new = evaluate_fn(pop_np)
      fitness = np.where(np.isfinite(fitness), fitness, FAILED_FITNESS)
      new = [dict(r, gen=gen, index=i, genes=pop_np[i].tolist(), fitness=float(fitness[i])) for i, r in enumerate(new)]
      rows = [r for r in rows if r["gen"] != gen] + new
      if on_generation is not None:
        on_generation(rows)
    state, _ = es.tell(kt, pop, jnp.asarray(fitness, jnp.float32), state, params)
  if final is not None:
    final.update(mean=np.asarray(state.mean, float), std=float(state.std), C=np.asarray(state.C, float))
  return rows
