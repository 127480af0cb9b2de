"""Tolerances by bisection through a stream of slots: the searches' scorer that spends physics
steps only where they decide a tolerance.

scoring.evaluate_gaits pushes every force of a protocol's ascending grid at every phase and runs
each rollout for the whole walk after the push. Here, per (gait, phase, direction), the same
grid's levels are bisected (about log2(levels + 1) pushes instead of all of them), and each push
runs in a slot of a fixed batch only until it is decided: fallen, back on its gait's steady band
for `converge_strikes` heel strikes in a row (rollout.Summary.converged), or walked for the
protocol's after_s (a timeout: tolerated, as the grid scorer counts a walk that did not fall).
A decided case leaves its slot at the end of a window, and the next push of its line, or another
pending case, takes the slot (programs.refill, the sweep engine's compiled programs). With
nothing left to start the batch shrinks (programs.compact), so that idle slots cost little.

The tolerance of a line is that of scoring.tolerances on the grid's outcomes when the line's
outcomes are monotone in force (tolerated up to a force, fallen above it). Where they are not,
bisection finds one fall-tolerate boundary and the grid scorer the first one; a push tolerated
by converging back to the gait that would have fallen later within after_s also counts as
tolerated here. docs/performance.md measures how often either happens (scripts/scorer_bench.py).
"""

import collections

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.base import host
from mjxwalk.base.status import Status
from mjxwalk.core import biped, rollout
from mjxwalk.engine import programs
from mjxwalk.search import scoring

METHODS = ("bisect", "ladder")
OUTCOMES = {Status.TOLERATED: "converged", Status.TIMEOUT: "walked_on"}  # how a case ended (else it fell)
WALK_STRIKES = 8  # heel strikes of the unpushed walk whose mean interval is its step period
TAIL_FROM = 128  # slots from which the stream's tail runs on fewer


def _lines(visited, n_u, n_p, n_fwd, n_bwd):
  """The (gait, phase, direction) lines to bisect: every visited phase of the first n_u gaits,
  forward (0) and backward (1); with each line's level count."""
  g, p, dr = np.meshgrid(np.arange(n_u), np.arange(n_p), np.arange(2), indexing="ij")
  g, p, dr = g.ravel(), p.ravel(), dr.ravel()
  keep = visited[g, p]
  g, p, dr = g[keep], p[keep], dr[keep]
  return g, p, dr, np.where(dr == 0, n_fwd, n_bwd)


class Lines:
  """The bounds of each line's tolerance over its ascending levels (n_levels (L,)): lo, the
  largest level seen tolerated (-1: none yet), and hi, the smallest seen to fall (n_levels: none
  yet), and the level each line pushes next ("bisect": the middle of the bounds; "ladder": the
  level above lo) until the bounds meet (hi = lo + 1).

  guess (L,), "bisect" only: each line's expected lo (-1 .. n - 1; below -1: none, the line is
  bisected from its whole range). Such a line pushes its guess first, then steps away from it by
  1, 2, 4 ... levels (an exponential search) until a push lands on the other side, then bisects
  the bracket: 2 pushes where the guess is right, against about log2(levels + 1) without one, and
  the same bounds on outcomes monotone in force."""

  def __init__(self, n_levels, method: str = "bisect", guess=None):
    if method not in METHODS:
      raise ValueError(f"method: {method!r} is not one of {', '.join(METHODS)}")
    self.n = np.asarray(n_levels, np.int64)
    self.lo, self.hi, self.method = np.full(self.n.size, -1), self.n.copy(), method
    g = np.full(self.n.size, -2) if guess is None or method != "bisect" else np.asarray(guess, np.int64)
    self.guess, self.pushes = np.where(g >= -1, np.clip(g, 0, self.n - 1), -1), np.zeros(self.n.size, np.int64)

  def next(self, k: int):
    """Line k's next level to push, or None once it is decided."""
    lo, hi, n, g = self.lo[k], self.hi[k], self.n[k], self.guess[k]
    if hi - lo <= 1:
      return None
    if self.method == "ladder":
      return int(lo + 1)
    if g >= 0 and (hi == n or lo == -1):  # the guess, then away from it until the bracket closes
      step = 1 << max(int(self.pushes[k]) - 1, 0)
      return int(g if self.pushes[k] == 0 else min(lo + step, n - 1) if hi == n else max(hi - step, 0))
    return int((lo + hi) // 2)

  def tell(self, k: int, level: int, fell: bool):
    """Line k's push at `level` fell, or not."""
    self.pushes[k] += 1
    if fell:
      self.hi[k] = min(self.hi[k], level)
    else:
      self.lo[k] = max(self.lo[k], level)

  def outcomes(self, k: int):
    """The monotone outcomes (fell per level) the bounds of line k imply."""
    return np.arange(self.n[k]) > self.lo[k]


def guess_levels(tol, forces):
  """The level (an index into ascending |forces|) a guessed tolerance tol (N, NaN: none) implies as
  a line's lo: the largest level whose force is at most |tol|, -1 below the smallest; -2 for NaN.
  The inverse of scoring.tolerances, with or without its midpoint."""
  tol = np.asarray(tol, float)
  lv = np.searchsorted(np.abs(np.asarray(forces, float)), np.abs(np.nan_to_num(tol, nan=0.0)) + 1e-9, side="right") - 1
  return np.where(np.isfinite(tol), lv, -2)


def relayed_guess(phase: int, own: dict, pop=None) -> float:
  """A line's guessed tolerance (N, NaN: none) from its gait's own decided tolerances at other
  phases (own: {phase index: N}): without a population guess (pop (phases,) N), their mean; with
  one, pop at this phase scaled by the mean ratio own / pop over those phases (where both are
  finite and pop is not 0), pop alone where none is."""
  vals = {q: v for q, v in own.items() if np.isfinite(v)}
  here = np.nan if pop is None else float(pop[phase])
  if pop is None or not np.isfinite(here):
    return float(np.mean(list(vals.values()))) if vals else here
  ratios = [v / pop[q] for q, v in vals.items() if np.isfinite(pop[q]) and pop[q] != 0]
  return here * float(np.mean(ratios)) if ratios else here


def solve(fell, method: str = "bisect", guess=None):
  """Lines run against known outcomes fell (L, F) (True: that level falls), from guess (L,) (Lines):
  (the monotone outcomes they imply (L, F), pushes per line (L,)). With "ladder", scoring.tolerances
  of the result is that of fell; with "bisect" too wherever fell is monotone in force."""
  fell = np.asarray(fell, bool)
  lines, pushes = Lines(np.full(fell.shape[0], fell.shape[1]), method, guess), np.zeros(fell.shape[0], int)
  for k in range(fell.shape[0]):
    while (level := lines.next(k)) is not None:
      lines.tell(k, level, bool(fell[k, level]))
      pushes[k] += 1
  return np.array([lines.outcomes(k) for k in range(fell.shape[0])]).reshape(fell.shape), pushes


class _Cases:
  """A growing case table (gait, phase, signed force, owner line or -1, level) that the host
  loop reads from (refill) and appends to (the next push of a line)."""

  def __init__(self, cap):
    self.gait = np.zeros(cap, np.int32)
    self.phase = np.zeros(cap, np.int32)
    self.force = np.zeros(cap, np.float32)
    self.line = np.full(cap, -1, np.int64)
    self.level = np.zeros(cap, np.int64)
    self.stop = np.full(cap, 2**30, np.int32)  # heel strikes after which the case is done
    self.n = 0

  def add(self, g, p, f, line=-1, level=0, stop=2**30):
    i = self.n
    self.gait[i], self.phase[i], self.force[i], self.line[i], self.level[i], self.stop[i] = g, p, f, line, level, stop
    self.n += 1
    return i


def evaluate_gaits(
  plist,
  proto: scoring.Protocol,
  models=None,
  chunk: int = 256,
  name: str = biped.DEFAULT_MODEL,
  pushed: int = None,
  window_s: float = 0.25,
  converge_strikes: int = 4,
  method: str = "bisect",
  rates_free: bool = False,
  repeat_bands: float = 0.0,
  guess=None,
  groups=None,
  relay: bool = False,
) -> dict:
  """scoring.evaluate_gaits's result (forward, backward, visited, steady, extra_fell, period_s)
  by bisection through the stream, plus "cost": the physics steps spent (settle_steps: the
  settle's; case_steps: the cases' own, a case counted from its push to its window's end;
  slot_steps: every slot's, idle ones included; and the steps and cases of those that converged,
  walked on to the horizon and fell), the pushes run and the windows. method:
  "bisect" halves each line's levels; "ladder" climbs them from the smallest and stops at the
  first fall (the grid scorer's tolerance, the largest force before the first fall, whatever the
  outcomes above it; about as many pushes as levels below the threshold). rates_free: the
  converged test leaves the joint rates at the heel strike out (rollout.rates_free); False (the
  default): the sweeps' test, every component. repeat_bands: a strike repeating its leg's previous
  one within this many bands counts as back on a steady gait too (rollout.Summary), for a searched
  gait that still drifts when the settle ends; 0 (the default): the sweeps' test. The looser test
  (True, 1.0) spends fewer steps and changes some outcomes (docs/performance.md, the scorer), so
  it is not the default. guess: (forward, backward) tolerances in N, each broadcast to (pushed
  gaits, phases), NaN where none: each line's search starts from it (Lines), e.g. the previous
  generation's median in a search (calibration.line_guess). groups: (gaits,) ints, -1 for none:
  gaits of a group (a candidate's, scored only if all of them walk) whose unpushed walk falls lose
  the pushes not yet run of every gait of the group (their tolerances NaN, their showcases fallen;
  cost's dropped_cases). relay ("bisect" only): the lines at odd phase indices wait for their two
  neighbours' (the phases on either side, on the circle) and start from a guess relayed from them
  (relayed_guess): a gait's own curve, where the population's median misses a robot that tolerates
  more or less everywhere."""
  if method not in METHODS:
    raise ValueError(f"method: {method!r} is not one of {', '.join(METHODS)}")
  m, ix, gp, mx, steps, (ok, snap_cs, snap_d, visited, ref, _) = scoring.settled(plist, proto, models, name)
  n_g = len(plist)
  n_u = n_g if pushed is None else int(pushed)
  n_p, n_e = scoring.n_lines(proto), len(proto.extra)
  ok, visited = np.asarray(ok), np.asarray(visited) & np.asarray(ok)[:, None]
  snaps = programs.Snapshots(cs=snap_cs, d=snap_d, ref=ref)
  levels = (np.asarray(proto.forward, float), -np.asarray(proto.backward, float))
  lg, lp, ld, nl = _lines(visited, n_u, n_p, len(levels[0]), len(levels[1]))
  if guess is not None:
    gl = [guess_levels(np.broadcast_to(np.asarray(t, float), (n_u, n_p)), lv) for t, lv in zip(guess, levels)]
    guess = np.where(ld == 0, gl[0][lg, lp], gl[1][lg, lp])
  lines = Lines(nl, method, guess)
  guess_n = None
  if guess is not None:
    guess_n = [np.broadcast_to(np.asarray(t, float), (n_u, n_p)) for t in guess]
  line_of = {(int(g), int(d), int(q)): k for k, (g, q, d) in enumerate(zip(lg, lp, ld))}

  def neighbours(h):  # the lines of h's gait and direction at the phases on either side (on the circle)
    keys = ((int(lg[h]), int(ld[h]), int((lp[h] + j) % n_p)) for j in (-1, 1))
    return [line_of[key] for key in keys if key in line_of]

  waits = {}  # a held line -> the neighbour lines it waits for
  if relay and method == "bisect" and n_p >= 3:
    for k in range(lg.size):
      if lp[k] % 2 == 1 and (nb := set(neighbours(k))):
        waits[k] = nb
  held_by = collections.defaultdict(list)
  for h, nb in waits.items():
    for k in nb:
      held_by[k].append(h)

  cases = _Cases(lg.size * (int(nl.max(initial=1)) + 1) + n_g * (n_e + 1))
  queue = collections.deque()
  walk_from = visited.argmax(axis=1)  # the first phase each gait visits
  walk_case = np.full(n_g, -1)
  for g in np.flatnonzero(ok):  # the unpushed walks first: a group whose walk falls is dropped early
    walk_case[g] = cases.add(g, walk_from[g], 0.0, -3, stop=WALK_STRIKES)
    queue.append(walk_case[g])
  for k in range(lg.size):  # each line's first push (a held line's once its neighbours are decided)
    if k not in waits:
      mid = lines.next(k)
      queue.append(cases.add(lg[k], lp[k], levels[ld[k]][mid], k, mid))

  def tolerance(k):
    return scoring.tolerances(lines.outcomes(k), np.abs(levels[ld[k]]), proto.midpoint)

  def release(k):  # line k is decided: start the held lines that waited for it alone
    for h in held_by.pop(k, ()):
      waits[h].discard(k)
      if waits[h]:
        continue
      own = {j: tolerance(j) for j in neighbours(h)}
      pg = None if guess_n is None else guess_n[ld[h]]
      t = relayed_guess(lp[h], {int(lp[j]): v for j, v in own.items()}, None if pg is None else pg[lg[h]])
      g = guess_levels(t, levels[ld[h]])
      lines.guess[h] = -1 if g < -1 else int(np.clip(g, 0, lines.n[h] - 1))
      if not dead[lg[h]] and (mid := lines.next(h)) is not None:
        queue.append(cases.add(lg[h], lp[h], levels[ld[h]][mid], h, mid))

  extra_case = np.full((n_g, n_e), -1)
  for e, (_, f) in enumerate(proto.extra):
    for g in np.flatnonzero(visited[:n_u, n_p + e]):
      extra_case[g, e] = cases.add(g, n_p + e, f, -2)
      queue.append(extra_case[g, e])
  group = np.full(n_g, -1) if groups is None else np.asarray(groups, np.int64)
  dead = np.zeros(n_g, bool)  # gaits whose group lost a walk (or a settle): their pushes are not run
  for g in np.flatnonzero(~ok & (group >= 0)):
    dead |= group == group[g]

  status = {}  # case -> (status, heel strikes, time it was decided, its first strike's time)
  win = steps(window_s)
  max_windows = int(np.ceil(steps(proto.after_s) / win))
  cost = dict(settle_steps=n_g * (steps(proto.settle_s) + steps(scoring.entries(proto)[2])), case_steps=0, slot_steps=0)
  cost.update({f"{how}_{k}": 0 for how in ("converged", "walked_on", "fell") for k in ("steps", "cases")})
  cost["dropped_cases"] = 0
  case_sh, repl, n_dev = programs.sharding()
  n_slots = host.batch_slots(chunk, n_dev)
  # the batch, and with nothing left to start a tail an eighth its size (for a batch of 128 or more:
  # below that the tail's own compile costs more than its idle slots)
  tail = max(n_dev, n_slots // 8 // n_dev * n_dev)
  sizes = [n_slots, tail] if n_slots >= TAIL_FROM else [n_slots]
  put = lambda a: jax.device_put(jnp.asarray(a), case_sh)
  mxd, gpd, snaps = jax.device_put((mx, gp, snaps), repl)
  scale = rollout.rates_free(ix, m.nq, m.nv) if rates_free else np.ones(ref.shape[-1], np.float32)
  scale = jax.device_put(jnp.asarray(scale), repl)

  def refill(slots, retire, take, idx, src):
    c = cases
    return programs.refill(
      snaps, slots, put(retire), put(idx.astype(np.int32)), put(c.gait[src]), put(c.phase[src]),
      put(np.where(take, c.force[src], 0.0).astype(np.float32)), put(np.full(idx.size, proto.duration_s, np.float32)),
      put(c.stop[src]), jnp.int32(converge_strikes), scale, jnp.float32(repeat_bands),
    )  # fmt: skip

  def take_from_queue(free):
    new = []
    while queue and len(new) < int(free.sum()):
      c = queue.popleft()
      if cases.line[c] == -3 or not dead[cases.gait[c]]:
        new.append(c)
      else:
        cost["dropped_cases"] += 1
    idx = np.full(free.size, -1, np.int64)
    idx[np.flatnonzero(free)[: len(new)]] = new
    take = idx >= 0
    return take, idx, np.where(take, idx, idx[take][0] if take.any() else 0)

  take, idx, src = take_from_queue(np.ones(n_slots, bool))
  slots = refill(programs.empty_slots(snaps, n_slots, put), np.ones(n_slots, bool), take, idx, src)
  windows = 0
  while (idx >= 0).any():
    active = idx >= 0
    if not queue and len(sizes) > 1 and active.sum() <= sizes[1] < n_slots:  # the tail: fewer slots
      live = np.flatnonzero(active)
      keep = np.concatenate([live, np.full(sizes[1] - live.size, live[0])])
      idx = np.where(np.arange(sizes[1]) < live.size, idx[keep], -1)
      slots = jax.device_put(programs.compact(slots, put(keep.astype(np.int32))), case_sh)
      slots = slots.replace(case=put(idx.astype(np.int32)))
      n_slots, sizes, active = sizes[1], sizes[1:], idx >= 0
    slots = programs.advance(mxd, ix, gpd, slots, win)
    got = (programs.harvest(slots, max_windows), slots.sm.strike_t[:, 0], slots.sm.t, slots.windows)
    res, first_t, t_end, wins = jax.device_get(got)
    windows += 1
    cost["slot_steps"] += n_slots * win
    cost["case_steps"] += int(active.sum()) * win
    case_np, done_np = res[0], res[1] & (res[0] >= 0)
    for s in np.flatnonzero(done_np):
      c = int(case_np[s])
      status[c] = (int(res[2][s]), int(res[3][s]), float(t_end[s]), float(first_t[s]))
      how = OUTCOMES.get(status[c][0], "fell")
      cost[f"{how}_steps"] += int(wins[s]) * win
      cost[f"{how}_cases"] += 1
      k = cases.line[c]
      if k == -3 and group[cases.gait[c]] >= 0 and status[c][0] not in (Status.TOLERATED, Status.TIMEOUT):
        dead |= group == group[cases.gait[c]]
      if k >= 0:  # a line's push: narrow its bounds, queue its next push
        lines.tell(k, int(cases.level[c]), status[c][0] not in (Status.TOLERATED, Status.TIMEOUT))
        if (mid := lines.next(k)) is None:
          release(k)
        elif not dead[lg[k]]:
          queue.append(cases.add(lg[k], lp[k], levels[ld[k]][mid], k, mid))
    if done_np.any() or not queue:
      retire = done_np | (case_np < 0)
      take, new_idx, src = take_from_queue(retire)
      keep_idx = np.where(retire & ~take, -1, case_np)
      idx = np.where(take, new_idx, keep_idx)
      slots = refill(slots.replace(case=put(keep_idx.astype(np.int32))), retire, take, idx, src)

  fell_of = lambda c: c < 0 or c not in status or status[c][0] not in (Status.TOLERATED, Status.TIMEOUT)
  out_f, out_b = np.full((n_g, n_p), np.nan), np.full((n_g, n_p), np.nan)
  for k in np.flatnonzero(~dead[lg]):
    (out_f if ld[k] == 0 else out_b)[lg[k], lp[k]] = tolerance(k)
  extra = np.ones((n_g, n_e), bool)
  for g, e in zip(*np.nonzero(extra_case >= 0)):
    extra[g, e] = fell_of(int(extra_case[g, e]))
  period, walk_fell = np.full(n_g, np.nan), np.ones(n_g, bool)
  for g in np.flatnonzero(walk_case >= 0):
    st, n_st, t_end, t_first = status[int(walk_case[g])]
    walk_fell[g] = st not in (Status.TOLERATED, Status.TIMEOUT)
    if st == Status.TOLERATED and n_st >= 3 and np.isfinite(t_first):  # done at its WALK_STRIKES-th strike
      period[g] = (t_end - t_first) / (n_st - 1)
  vis = visited[:, :n_p].copy()
  vis[n_u:] = False
  cost.update(pushes=int(cases.n) - cost["dropped_cases"], windows=windows)
  return dict(
    forward=np.where(vis, out_f, np.nan),
    backward=np.where(vis, out_b, np.nan),
    visited=vis,
    steady=ok & ~walk_fell,
    extra_fell=np.where(visited[:, n_p:], extra, True),
    period_s=period,
    cost=cost,
  )
