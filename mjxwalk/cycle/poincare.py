"""Return maps of discrete-time systems: the first event, fixed points, Jacobians and multipliers.

Generic over the system: a `step(carry) -> carry` advancing it one tick, an `event(old, new) -> bool`
marking the section, and a flat state x (D,) that `set_state(template, x)` writes into a carry and
`get_state(carry)` reads back. The biped's instance is `mjxwalk.cycle.stability`; the tests check these
functions on systems whose multipliers are known in closed form.

Phases wrap: `periodic` (D,) bool marks the components compared modulo 2 pi.
"""

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.base.constants import TWO_PI


def first_event(step, event, carry, max_ticks: int):
  """Steps carry until event(old, new) first holds. Returns (carry just after the event, ticks
  taken, found). Vmappable (a batch runs until its last member's event) and forward-differentiable."""

  def cond(c):
    k, found, _ = c
    return (~found) & (k < max_ticks)

  def body(c):
    k, _, cur = c
    new = step(cur)
    return k + 1, event(cur, new), new

  k, found, out = jax.lax.while_loop(cond, body, (jnp.int32(0), jnp.bool_(False), carry))
  return out, k, found


def wrap(dx, periodic):
  """dx with its periodic components wrapped into [-pi, pi)."""
  return jnp.where(periodic, jnp.mod(dx + jnp.pi, TWO_PI) - jnp.pi, dx)


def return_map(step, event, get_state, set_state, template, max_ticks: int):
  """P(x) -> (x', ticks, found): the state at the next event, starting from state x at the section."""

  def P(x):
    out, k, found = first_event(step, event, set_state(template, x), max_ticks)
    return get_state(out), k, found

  return P


def crossing_map(step, g, get_state, set_state, template, max_ticks: int, periodic=None, min_ticks: int = 1):
  """P(x) -> (x', ticks, found) on a smooth section: the first tick across which g(carry) rises
  through 0, the state linearly interpolated to the crossing (periodic components across their
  wrap), ticks fractional. Unlike a section on an event counted at a tick (an impact), this map is
  as smooth as the flow between ticks: a start moved by less than a tick moves its return by as
  little. set_state must put the carry on the section (g = 0); a crossing before min_ticks (a
  start a rounding below the section) does not count."""

  def P(x):
    def cond(c):
      k, found, _, _ = c
      return (~found) & (k < max_ticks)

    def body(c):
      k, _, _, cur = c
      new = step(cur)
      return k + 1, (k + 1 >= min_ticks) & (g(cur) < 0) & (g(new) >= 0), cur, new

    c0 = set_state(template, x)
    k, found, old, new = jax.lax.while_loop(cond, body, (jnp.int32(0), jnp.bool_(False), c0, c0))
    g0, g1 = g(old), g(new)
    s = jnp.where(found, -g0 / jnp.where(g1 - g0 == 0, 1.0, g1 - g0), 0.0)
    a, b = get_state(old), get_state(new)
    d = b - a if periodic is None else wrap(b - a, periodic)
    return a + s * d, k - 1 + s, found

  return P


def fd_jacobian(P, x, h, periodic):
  """Central differences of P at x, every column at once (vmapped): step h (D,) per component.

  Returns (J (D, D), found (2D,) whether every perturbed run reached the section)."""
  d = x.shape[0]
  e = jnp.diag(h)
  xs = jnp.concatenate([x + e, x - e])
  ys, _, found = jax.vmap(P)(xs)
  J = wrap(ys[:d] - ys[d:], periodic) / (2.0 * h[:, None])  # row i: the change from x_i
  return J.T, found


def multipliers(J):
  """Eigenvalues of J, largest modulus first (numpy, complex)."""
  ev = np.linalg.eigvals(np.asarray(J, np.float64))
  return ev[np.argsort(-np.abs(ev), kind="stable")]


def iterate(P, x, n: int, periodic):
  """x, P(x), ..., P^n(x) (n + 1, D) with the phases kept continuous; and every step's found."""
  xs, oks = [x], []
  for _ in range(n):
    y, _, ok = P(xs[-1])
    xs.append(xs[-1] + wrap(y - xs[-1], periodic))
    oks.append(bool(ok))
  return jnp.stack(xs), np.array(oks, bool)


def decay_per_stride(dev, floor, skip: int = 1):
  """The geometric decay rate of a transient: exp of the least-squares slope of log dev[k] over
  the iterates k >= skip whose deviation is above `floor` (a number or one per iterate: the
  noise the transient sinks into). NaN if fewer
  than two such iterates. Returns (rate, indices used)."""
  dev = np.asarray(dev, float)
  k = np.arange(dev.size)
  use = (k >= skip) & (dev > floor)
  # Only the leading run above the floor: once the transient reaches the jitter it stays there.
  first_below = np.flatnonzero((k >= skip) & ~use)
  if first_below.size:
    use &= k < first_below[0]
  if use.sum() < 2:
    return float("nan"), k[use]
  slope = np.polyfit(k[use], np.log(dev[use]), 1)[0]
  return float(np.exp(slope)), k[use]


# Pairs per vmapped batch (twice as many lanes): one compiled program's size, and what holds a
# map's batch in memory. It was first chosen to stay under 327 lanes, where jaxlib 0.10.2's CPU
# miscompile of the DMP forcing began (the "lane artifact": mjxwalk.base.xla_guard, docs/numerics.md);
# with the forcing rewritten and the guard in force a batch's size no longer changes a lane's result.
PAIR_CHUNK = 128


def random_differences(
  P, x, scale, sigma: float, n_pairs: int, key, periodic, ticks=None, tick_tol: float = 0.2, mask=None, chunk=PAIR_CHUNK
):
  """Central differences along n_pairs random directions: for each u (standard normal per
  component), d = sigma * scale * u and the half-difference (P(x + d) - P(x - d)) / 2, both in
  units of scale. Unlike coordinate differences, a least-squares fit over many of them
  (fit_jacobian) averages over where each run's events fall between ticks: a sampled system's map
  jumps wherever an event moves by a tick. Returns (A (n, D), B (n, D), ok (n,)): ok where both
  runs reached the section and, given the unperturbed return's `ticks`, both returned within
  tick_tol of it (a return a whole event late, a skipped or an extra one, is another branch of the
  map, not its linear part). mask (D,) bool: only these components are perturbed, and A and B
  keep only them (the map restricted to a subspace). The pairs run `chunk` at a time (one program,
  the last chunk padded)."""
  mask = np.ones(x.shape[0], bool) if mask is None else np.asarray(mask, bool)
  u = jax.random.normal(key, (n_pairs, x.shape[0])) * jnp.asarray(mask, float)
  dx = sigma * u * scale
  dy, ok = _pair_returns(P, x, dx, periodic, ticks, tick_tol, chunk)
  A, B = np.asarray(dx / scale, np.float64)[:, mask], np.asarray(dy / scale, np.float64)[:, mask]
  return A, B, ok


def basis_differences(
  P, x, scale, basis, sigma: float, n_pairs: int, key, periodic, ticks=None, tick_tol=0.2, chunk=PAIR_CHUNK
):
  """random_differences along the columns of `basis` (D, k), orthonormal in units of scale (e.g.
  the directions a contact allows): d = sigma * scale * (basis @ u), u standard normal (k,).
  Returns (A (n, k): sigma * u, B (n, k): the half-differences projected on the basis, ok (n,),
  off (n,): the norm of each half-difference's part off the basis, in units of scale)."""
  basis = np.asarray(basis, np.float64)
  u = jax.random.normal(key, (n_pairs, basis.shape[1]))
  dx = sigma * (u @ jnp.asarray(basis.T, jnp.float32)) * scale
  dy, ok = _pair_returns(P, x, dx, periodic, ticks, tick_tol, chunk)
  Bs = np.asarray(dy / scale, np.float64)
  B = Bs @ basis
  off = np.linalg.norm((Bs - B @ basis.T) * (np.abs(basis).sum(axis=1) > 0), axis=1)
  return sigma * np.asarray(u, np.float64), B, ok, off


def paired_batches(groups: int, repeats: int, lanes: int = 2 * PAIR_CHUNK):
  """Batches over runs laid out group-major (groups x repeats: a run's pair is the same repeat of
  another group), each batch the same `r` repeats of every group, groups * r <= lanes: a run and
  its pair share a batch and their offset in it, as the pairs of _pair_returns do. Yields (index
  array (groups * r,), which of them to keep): the last batch is padded to the same size (one
  program) with repeats from the start."""
  r = max(1, min(repeats, lanes // groups))
  for lo in range(0, repeats, r):
    j = np.arange(lo, lo + r)
    keep = np.tile(j < repeats, groups)
    yield (np.arange(groups)[:, None] * repeats + (j % repeats)[None]).ravel(), keep


def in_paired_batches(fn, groups: int, repeats: int, *batched, lanes: int = 2 * PAIR_CHUNK):
  """fn over runs laid out group-major (each argument's leaves with groups * repeats rows), one
  paired_batches batch at a time: its outputs (a tuple of arrays, a row per run) as numpy, back in
  the runs' order."""
  parts = []
  for idx, keep in paired_batches(groups, repeats, lanes):
    out = fn(*(jax.tree.map(lambda a: a[idx], b) for b in batched))
    parts.append((idx[keep], [np.asarray(a)[keep] for a in out]))
  order = np.argsort(np.concatenate([i for i, _ in parts]))
  return tuple(np.concatenate([o[j] for _, o in parts])[order] for j in range(len(parts[0][1])))


def _pair_returns(P, x, dx, periodic, ticks, tick_tol, chunk):
  """(P(x + dx) - P(x - dx)) / 2 per row of dx (n, D), and where both runs returned regularly."""
  n_pairs = dx.shape[0]
  parts = []
  for lo in range(0, n_pairs, chunk):
    idx = np.arange(lo, lo + chunk) % n_pairs
    parts.append(jax.device_get(jax.vmap(P)(jnp.concatenate([x + dx[idx], x - dx[idx]]))))
  ys_p, k_p, f_p = (np.concatenate([p[i][:chunk] for p in parts])[:n_pairs] for i in range(3))
  ys_m, k_m, f_m = (np.concatenate([p[i][chunk:] for p in parts])[:n_pairs] for i in range(3))
  ys, k, found = np.concatenate([ys_p, ys_m]), np.concatenate([k_p, k_m]), np.concatenate([f_p, f_m])
  dy = wrap(ys[:n_pairs] - ys[n_pairs:], periodic) / 2.0
  ok = np.array(found)
  if ticks is not None:
    ok = ok & (np.abs(np.asarray(k) - ticks) <= tick_tol * ticks)
  return dy, ok[:n_pairs] & ok[n_pairs:]


def bootstrap_radii(A, B, draws: int, seed: int):
  """The fitted spectral radius of each of `draws` bootstrap resamples of the difference pairs:
  (A, B) the scaled inputs and half-differences of fit_jacobian. (draws,)."""
  rng = np.random.default_rng(seed)
  radii = []
  for _ in range(draws):
    k = rng.integers(0, A.shape[0], A.shape[0])
    J, _ = fit_jacobian(A[k], B[k], np.ones(A.shape[1]))
    radii.append(np.abs(multipliers(J)[0]))
  return np.array(radii)


def bootstrap_radius(A, B, draws: int, seed: int):
  """The spread of bootstrap_radii: (std, 5th and 95th percentiles)."""
  radii = bootstrap_radii(A, B, draws, seed)
  return float(radii.std()), float(np.percentile(radii, 5)), float(np.percentile(radii, 95))


def r_squared(A, B, J, scale):
  """Per component of the image, the fraction of the half-differences' variance (about zero: a
  central difference has no offset) that the fitted J explains: 1 - SS_res / SS_tot, in units of
  scale. A map that is linear at the fit's sigma gives 1; jumps of a tick, a branch or a contact
  change lower it."""
  s = np.asarray(scale, np.float64)
  Js = (np.asarray(J, np.float64) * s[None, :] / s[:, None]).T  # back to the scaled units of A, B
  res = np.sum((A @ Js - B) ** 2, axis=0)
  tot = np.sum(B**2, axis=0)
  return 1.0 - res / np.where(tot > 0, tot, np.inf)


def fit_jacobian(A, B, scale):
  """The least-squares J with B = A J^T (scaled units), back in the state's units; and the fit's RMS
  residual in units of scale."""
  Js, *_ = np.linalg.lstsq(A, B, rcond=None)
  res = float(np.sqrt(np.mean((A @ Js - B) ** 2)))
  s = np.asarray(scale, np.float64)
  return (Js.T * s[:, None]) / s[None, :], res


def leading_mode(J):
  """(lambda_1, v_1, u_1) of J: the largest-modulus eigenvalue, its right eigenvector, and its left
  one scaled so that u_1 . v_1 = 1 (numpy, complex). Projected on u_1, a deviation's component
  along v_1 is read out however non-normal J is: it shrinks by |lambda_1| and turns by
  arg(lambda_1) each stride."""
  w, V = np.linalg.eig(np.asarray(J, np.float64))
  k = int(np.argmax(np.abs(w)))
  U = np.linalg.inv(V)
  return w[k], V[:, k], U[k]


def mode_decay(coefficients, floor: float, skip: int = 1):
  """The per-stride rate |c_{k+1} / c_k| and turn arg(c_{k+1} / c_k) of a mode's coefficients c
  (strides + 1,) complex: the rate by decay_per_stride over the strides above floor, the turn the
  median of the angles between them. (rate, turn [rad], strides used)."""
  c = np.asarray(coefficients, complex)
  rate, used = decay_per_stride(np.abs(c), floor, skip)
  if used.size < 2:
    return float("nan"), float("nan"), used
  turns = np.angle(c[used[1:]] / c[used[:-1]])
  return rate, float(np.median(turns)), used


def zero_amplitude(amplitudes, rates):
  """The rate extrapolated to zero amplitude: the intercept of the least-squares line of rate
  against amplitude (finite rates only; NaN with fewer than two). A map's nonlinear part moves the
  measured rate with the start's size; the linear part, the multiplier, is what is left at zero."""
  a, r = np.asarray(amplitudes, float), np.asarray(rates, float)
  ok = np.isfinite(r)
  if ok.sum() < 2:
    return float("nan")
  return float(np.polyfit(a[ok], r[ok], 1)[1])


LADDER_BOUND = 30.0  # band units: a ladder run this far from x has left the cycle (its starts: 8 at most)


def amplitude_ladder(
  P,
  x,
  direction,
  amplitudes,
  strides: int,
  repeats: int,
  key,
  periodic,
  scale,
  u,
  spread=0.05,
  bound=LADDER_BOUND,
  lanes=2 * PAIR_CHUNK,
):
  """The leading mode's decay from starts of growing size: for each amplitude a (band units), the
  starts x + scale (a direction + spread n) for `repeats` draws n, each paired with the start
  x + scale spread n (the same draw, no offset), all iterated `strides` strides in one batch; the
  paired deviations (band units) projected on u (leading_mode's left eigenvector) and averaged
  over the draws, so that the map's own jitter, shared by a pair up to where their events part,
  mostly cancels and the rest shrinks by sqrt(repeats). Per amplitude (rate, turn, strides used,
  runs used, |mean coefficient| per stride, its floor per stride) from mode_decay above three
  standard errors; and zero_amplitude over them. A run that strays more than `bound` band units
  from x on the mode's components (a fall: where the section is a clock's, as phi_ref's without
  reset, a fallen robot still crosses it) is left out, with its pair. The runs go `lanes` to a
  batch, each beside its pair (paired_batches)."""
  scale, d = np.asarray(scale, np.float64), x.shape[0]
  n = spread * np.asarray(jax.random.normal(key, (repeats, d)))
  offs = np.asarray(direction, np.float64)[None, :] * np.asarray(amplitudes, np.float64)[:, None]  # (K, D)
  starts = np.concatenate([(offs[:, None, :] + n[None]).reshape(-1, d), n]) * scale  # K R runs, then R bases
  on = np.abs(np.asarray(u)) > 0  # the components the mode is read on

  def iterate(batch):  # (runs, strides + 1, D) and which runs stayed on this cycle
    run, good = [jnp.asarray(x) + jnp.asarray(batch)], np.ones(batch.shape[0], bool)
    for _ in range(strides):
      y, _, found = jax.vmap(P)(run[-1])
      run.append(run[-1] + wrap(y - run[-1], periodic))
      far = np.linalg.norm((np.asarray(wrap(run[-1] - x, periodic)) / scale)[:, on], axis=1)
      good &= np.asarray(found) & (far <= bound)  # a fall or another branch is no transient of this cycle
    return jnp.stack(run, axis=1), good

  xs, ok = in_paired_batches(iterate, len(amplitudes) + 1, repeats, starts, lanes=lanes)
  k, base = len(amplitudes), xs[-repeats:]
  out = []
  for i in range(k):
    runs = xs[i * repeats : (i + 1) * repeats]
    use = ok[i * repeats : (i + 1) * repeats] & ok[-repeats:]
    c = (np.asarray(wrap(runs - base, periodic)) / scale) @ np.asarray(u)  # (R, strides + 1)
    if use.sum() < 2:
      nan = np.full(strides + 1, np.nan)
      out.append((float("nan"), float("nan"), np.array([], int), int(use.sum()), nan, nan))
      continue
    c = c[use]
    floor = 3.0 * np.std(np.abs(c), axis=0, ddof=1) / np.sqrt(c.shape[0])
    rate, turn, used = mode_decay(c.mean(axis=0), floor)
    out.append((rate, turn, used, int(use.sum()), np.abs(c.mean(axis=0)), floor))
  return out, zero_amplitude(amplitudes, [r[0] if r[2].size >= 5 else np.nan for r in out])  # 5+ strides


def leading_mode_ladder(
  P, x, J, mask, scale, periodic, amplitudes, strides: int, repeats: int, key, direction=None
) -> dict:
  """amplitude_ladder along `direction` (D,) (default Re(v_1) of J, a Jacobian fitted on the
  components `mask`, in the state's units), read on J's left eigenvector: a JSON-able dict with the
  zero-amplitude rate, the leading multiplier as [modulus, angle] and a row per amplitude (band
  units). Along v_1 the start is the mode itself; where the components' bands are unequal in
  noise, a start along a quiet component reads the same rate with less of it."""
  mask, scale = np.asarray(mask, bool), np.asarray(scale, np.float64)
  s = scale[mask]
  lam, v, u = leading_mode(np.asarray(J) * s[None, :] / s[:, None])  # J in band units
  left = np.zeros(mask.size, complex)
  left[mask] = u
  if direction is None:
    direction = np.zeros(mask.size)
    direction[mask] = np.real(v) / np.linalg.norm(np.real(v))
  rows, zero = amplitude_ladder(P, x, direction, amplitudes, strides, repeats, key, periodic, scale, left)
  return dict(
    zero_amplitude_decay=zero,
    leading_multiplier=[float(abs(lam)), float(np.angle(lam))],
    rows=[
      dict(
        amplitude=float(a),
        rate=r,
        turn_rad=t,
        strides_used=int(used.size),
        runs=n,
        modulus=[float(v) for v in mod],
        floor=[float(v) for v in fl],
      )  # fmt: skip
      for a, (r, t, used, n, mod, fl) in zip(amplitudes, rows)
    ],
  )
