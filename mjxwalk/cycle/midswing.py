"""The biped's smooth Poincaré section: phi_ref crossing a value mid-way through the left stance,
where one sole is on the ground and the flow between ticks is smooth (poincare.crossing_map), with
perturbations that keep that contact: the stance sole's height and its contact point's velocity
unchanged to first order. The return map is fitted on that subspace of the slow state
(Layout.slow, phi_ref left out: it is the section's coordinate).

The heel-strike section of stability.analyse sits on an impact: both soles down, a tick-counted
event, a 4 mm perturbation putting a sole into the ground or lifting it. Here a perturbation moves
the two impacts inside the stride by fractions of a tick, which the fit averages over; how well it
does is what `r2` says at each difference size and pair count."""

import functools

import jax
import jax.numpy as jnp
import mujoco
import numpy as np

from mjxwalk.base.constants import TWO_PI
from mjxwalk.core import biped, rollout
from mjxwalk.cycle import poincare, stability
from mjxwalk.robot import gait

SIGMAS = (0.05, 0.1, 0.2, 0.4)  # difference sizes, in band units (stability.SCALE)
PAIR_COUNTS = (64, 128, 256)  # the headline fit refitted on its first n pairs: has it converged?
R2_HEADLINE = 0.8  # the headline fit: the smallest size whose R^2 over the fitted subspace reaches this
TRIM = (5.0, 0.1)  # a pair is an outlier past median + 5 MAD of the residual norms; at most 10 % of pairs go
SCAN = (3, 81, 0.4)  # the smoothness scan: random directions, points along each, and its half-width (band units)


def phase_gap(carry, c):
  """The section's function: phi_ref - c wrapped to [-pi, pi), rising through 0 at the section."""
  return jnp.mod(carry[0].cpg.phi_ref - c + jnp.pi, TWO_PI) - jnp.pi


@functools.partial(jax.jit, static_argnames=("ix", "lay", "max_ticks", "min_ticks"))
def _crossing(mx, ix, lay, max_ticks: int, min_ticks: int, p, template, c, x, push):
  return poincare.crossing_map(
    stability.stepper(mx, ix, p, push),
    lambda cr: phase_gap(cr, c),
    lambda cr: stability.get_state(lay, cr),
    lambda cr, x: stability.set_state(lay, cr, x),
    template,
    max_ticks,
    lay.periodic,
    min_ticks,
  )(x)


@functools.partial(jax.jit, static_argnames=("ix", "max_ticks"))
def _half_stance(mx, ix, p, carry, max_ticks: int):
  """phi_ref half-way (in ticks) from the left heel strike of `carry` to the next heel strike."""
  step = stability.stepper(mx, ix, p)
  _, k, _ = poincare.first_event(step, lambda o, n: rollout.counted_strike(o[0], n[0]), carry, max_ticks)
  mid = jax.lax.fori_loop(0, k // 2, lambda _, c: step(c), carry)
  return mid[0].cpg.phi_ref


@functools.partial(jax.jit, static_argnames=("ix", "max_ticks"))
def _to_section(mx, ix, p, carry, c, max_ticks: int):
  rise = lambda o, n: (phase_gap(o, c) < 0) & (phase_gap(n, c) >= 0)
  return poincare.first_event(stability.stepper(mx, ix, p), rise, carry, max_ticks)


def section(m, mx, ix, p, strike_carry):
  """(carry on the section, its phi_ref value c) from a carry at a left heel strike."""
  n = int(round(stability.NO_STRIDE_S / m.opt.timestep))
  c = _half_stance(mx, ix, p, strike_carry, n)
  carry, _, found = _to_section(mx, ix, p, strike_carry, c, n)
  return carry, float(c), bool(found)


def settled(m, mx, ix, lay: stability.Layout, p, settle_s: float, mask):
  """Gait p's map on the section after settle_s of walking, its adaptation frozen: a dict of P
  (a partial of _crossing: P(x, push)), Pn (unpushed), the fixed point x (the mean of
  JITTER_STRIDES unpushed returns, xs), the stride's ticks, the contact basis over `mask` and its
  info, the section's phi_ref c and the carry on it (template); None where the gait fell."""
  carry, fell = stability.settled_section(m, mx, ix, p, settle_s)
  if fell:
    return None
  p_map, n_max = stability.frozen(p), int(round(stability.NO_STRIDE_S / m.opt.timestep))
  template, c, found = section(m, mx, ix, p_map, carry)
  if not found:
    return None
  P = functools.partial(_crossing, mx, ix, lay, n_max, n_max // 4, p_map, template, jnp.float32(c))
  Pn = lambda x: P(x, rollout.no_push())
  xs, _ = poincare.iterate(Pn, stability.get_state(lay, template), stability.JITTER_STRIDES, lay.periodic)
  x_star = xs[1:].mean(axis=0)
  ticks = float(np.mean(np.asarray(jax.vmap(Pn)(xs[1:])[1])))
  basis, info = contact_basis(m, ix, lay, template, mask)
  return dict(P=P, Pn=Pn, x=x_star, xs=xs, ticks=ticks, basis=basis, info=info, c=c, template=template)


@functools.partial(jax.jit, static_argnames=("ix", "lay", "max_ticks", "min_ticks", "strides"))
def _transients_jit(mx, ix, lay, max_ticks, min_ticks, p, template, c, starts, push, strides):
  P = lambda x, pu: _crossing(mx, ix, lay, max_ticks, min_ticks, p, template, c, x, pu)
  return jax.vmap(lambda x0, pu: stability.stride_iterates(P, x0, pu, strides, lay.periodic))(starts, push)


def transients(P, starts, push, strides: int):
  """stability.stride_iterates on this section from each start with each push (batched alike; P:
  a `settled` map), for stability.measured_decay."""
  return _transients_jit(*P.args, starts, push, strides)


def contact_basis(m, ix: biped.Index, lay: stability.Layout, carry, mask):
  """An orthonormal basis (D, k), in units of lay.scale, of the directions among `mask`'s
  components that keep the stance sole (the lower one) on the ground to first order: its centre's
  height and its contact point's horizontal and vertical velocity unchanged (MuJoCo C's point
  Jacobians at the state of `carry`). Also a dict: the stance sole, the swing sole's clearance (m)."""
  _, d = carry
  md = mujoco.MjData(m)
  md.qpos[:], md.qvel[:] = np.asarray(d.qpos), np.asarray(d.qvel)
  mujoco.mj_forward(m, md)
  soles = np.asarray(ix.sole_geoms)
  z = md.geom_xpos[soles, 2]
  g = soles[np.argmin(z)]
  body, centre = int(m.geom_bodyid[g]), md.geom_xpos[g].copy()
  point = centre - np.array([0.0, 0.0, ix.sole_radius])
  jc, jp = np.zeros((3, m.nv)), np.zeros((3, m.nv))
  mujoco.mj_jac(m, md, jc, None, centre, body)
  mujoco.mj_jac(m, md, jp, None, point, body)
  names, nk = lay.names, len(lay.keep_qpos)
  C = np.zeros((3, len(names)))
  C[0, :nk] = jc[2, list(lay.keep_qpos)]  # qpos and qvel share their indices: hinges and slides only
  C[1, nk : nk + m.nv], C[2, nk : nk + m.nv] = jp[0], jp[2]
  mask = np.asarray(mask, bool)
  Cs = C[:, mask] * np.asarray(lay.scale, np.float64)[mask]
  _, sv, vt = np.linalg.svd(Cs)
  rank = int((sv > 1e-9 * sv[0]).sum())
  basis = np.zeros((len(names), mask.sum() - rank))
  basis[mask] = vt[rank:].T
  info = dict(stance="left" if g == soles[0] else "right", swing_clearance_m=float(z.max() - z.min()), constraints=rank)
  return basis, info


def scan(Pn, x, basis, scale, periodic, seed: int, dirs: int = SCAN[0], points: int = SCAN[1], width: float = SCAN[2]):
  """The map along `dirs` random directions of the basis, at `points` evenly spaced sizes in
  [-width, width] band units: (t (points,), the returns' deviation from x projected on the basis
  (dirs, points, k)), and the median size of the first and second differences between neighbouring
  points: a smooth map has second differences far below its first (their ratio about the spacing),
  a map with a noise floor has them about as large; and the directions (state units)."""
  rng = np.random.default_rng(seed)
  t = np.linspace(-width, width, points)
  ys, dirs_ = [], []
  for _ in range(dirs):
    u = rng.standard_normal(basis.shape[1])
    d = (basis @ (u / np.linalg.norm(u))) * scale
    y = jax.vmap(Pn)(x[None] + jnp.asarray(t, jnp.float32)[:, None] * jnp.asarray(d, jnp.float32)[None])[0]
    ys.append((np.asarray(poincare.wrap(y - x[None], periodic)) / scale) @ basis)
    dirs_.append(d)
  ys = np.stack(ys)
  return t, ys, dict(differences(ys), spacing=float(t[1] - t[0])), dirs_


def differences(ys):
  """The median sizes of the first and second differences between neighbouring points of scans
  (dirs, points, k), over the components the scans move (on the full state the controller's
  states a gait forgets within a stride return unmoved, and would make the medians 0)."""
  ys = np.asarray(ys, np.float64)
  d1, d2 = np.abs(np.diff(ys, axis=1)), np.abs(np.diff(ys, 2, axis=1))
  live = np.nanmax(d1, axis=(0, 1)) > 0
  if live.any():
    d1, d2 = d1[..., live], d2[..., live]
  return dict(first_difference=float(np.nanmedian(d1)), second_difference=float(np.nanmedian(d2)))


def scan_c(m, ix, lay, p, template, c: float, x, direction, t, basis):
  """The first of `scan`'s lines again in MuJoCo C (float64, its own solver) with the same
  controller ticked beside it as the 1 kHz loop ticks it (tick.make_step): each start
  x + t_i * direction (direction in the state's units) walked from the template's time and
  controller state to phi_ref's next rise through c, interpolated between ticks. Returns the
  returns' deviation from x projected on the basis (points, k); NaN rows where none returned."""
  from mjxwalk.core import tick

  step, flat0, unravel = tick.make_step(p, jax.device_get(template[0]))
  keep, nk, scale = list(lay.keep_qpos), len(lay.keep_qpos), np.asarray(lay.scale, np.float64)
  n_max = int(round(stability.NO_STRIDE_S / m.opt.timestep))
  gap = lambda phi: (phi - c + np.pi) % TWO_PI - np.pi
  q0, t0, n_mech = np.asarray(template[1].qpos, np.float64), float(template[1].time), nk + m.nv
  rows = []
  for ti in t:
    xi = np.asarray(x, np.float64) + ti * np.asarray(direction, np.float64)
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:], d.time = q0, xi[nk:n_mech], t0
    d.qpos[keep] = xi[:nk]
    mujoco.mj_forward(m, d)
    flat, y = flat0, None
    state = lambda f: np.concatenate([d.qpos[keep], d.qvel, [float(unravel(f).cpg.phi_ref)]])
    prev = state(flat)
    for k in range(n_max):
      touch = (d.sensordata[list(ix.touch)] > 0).astype(float)
      att = [d.qpos[ix.pitch], d.qvel[ix.dpitch]]  # the torso's pitch and rate: a posture robot reads them
      sens = np.concatenate([[d.time], d.qpos[list(ix.q)], d.qvel[list(ix.dq)], touch, att])
      flat, out = step(flat, jnp.asarray(sens, jnp.float32))
      biped.set_ctrl(ix, d, out[: len(ix.q)])
      mujoco.mj_step(m, d)
      cur = state(flat)
      g0, g1 = gap(prev[-1]), gap(cur[-1])
      if k + 1 >= n_max // 4 and g0 < 0 <= g1:
        y = prev + (-g0 / (g1 - g0)) * (cur - prev)
        break
      prev = cur
    dev = np.zeros(len(lay.names))
    if y is None:
      rows.append(np.full(basis.shape[1], np.nan))
      continue
    dev[: n_mech + 1] = (
      np.asarray(poincare.wrap(y - xi[: n_mech + 1], lay.periodic[: n_mech + 1])) / scale[: n_mech + 1]
    )
    rows.append(dev @ basis)
  return np.array(rows)


def outliers(A, B, k: float = TRIM[0], share: float = TRIM[1], rounds: int = 5):
  """The pairs (rows of A -> B) a linear map does not carry: a pair whose residual norm lies past
  median + k MAD of the kept pairs' (the MAD scaled to a normal's sd) is left out and the map
  refitted, until nothing changes; if more than share of the pairs would go, none does (the map
  itself is not linear there, and no pair is an outlier). Returns the boolean mask of outliers."""
  n = len(A)
  out = np.zeros(n, bool)
  for _ in range(rounds):
    J, _ = poincare.fit_jacobian(A[~out], B[~out], np.ones(A.shape[1]))
    r = np.linalg.norm(A @ J.T - B, axis=1)
    med = np.median(r[~out])
    new = r > med + k * 1.4826 * np.median(np.abs(r[~out] - med))
    if new.sum() > share * n:
      return np.zeros(n, bool)
    if (new == out).all():
      break
    out = new
  return out


def fit(A, B, seed, trim: bool = True):
  """The map fitted on the pairs but the outliers (trim), with the fit on every pair beside it."""
  drop = outliers(A, B) if trim else np.zeros(len(A), bool)
  J, res = poincare.fit_jacobian(A[~drop], B[~drop], np.ones(A.shape[1]))
  r2 = poincare.r_squared(A[~drop], B[~drop], J, np.ones(A.shape[1]))
  tot = lambda J_, a, b: float(1.0 - np.sum((a @ J_.T - b) ** 2) / np.sum(b**2))
  mult, rad = stability.spectrum(J)
  radii = poincare.bootstrap_radii(A[~drop], B[~drop], 200, seed)
  std, p5, p95 = float(radii.std()), float(np.percentile(radii, 5)), float(np.percentile(radii, 95))
  out = dict(
    residual=res, r2_overall=tot(J, A[~drop], B[~drop]), r2_min=float(np.min(r2)), r2=[float(v) for v in r2],
    spectral_radius=rad, radius_p5_p95=[p5, p95], radius_std=std, radius_draws=radii, multipliers=mult, J=J,
    outliers=int(drop.sum()),
  )  # fmt: skip
  if drop.any():  # every pair's fit, for comparison
    J_all, _ = poincare.fit_jacobian(A, B, np.ones(A.shape[1]))
    out["all_pairs"] = dict(r2_overall=tot(J_all, A, B), spectral_radius=stability.spectrum(J_all)[1])
  return out


def gait_at(model: str = biped.DEFAULT_MODEL, timestep: float = None, reset: bool = True, **params):
  """(MuJoCo model, Index, MJX model, ControllerParams) of `model`'s gait at a physics step and
  control period of `timestep` s (None: the MJCF's), with or without reset."""
  m = biped.load_model(model)
  if timestep:
    m.opt.timestep = timestep
  ix, mx = biped.Index.of(m), rollout.put_model(m)
  return m, ix, mx, gait.model_params(m, model, reset=1.0 if reset else 0.0, dt=float(m.opt.timestep), **params)


def analyse(reset: bool = True, settle_s: float = 20.0, sigmas=SIGMAS, pairs: int = 256, settles: int = 5,
            seed: int = 0, amplitudes=stability.AMPLITUDES, strides: int = 16, repeats: int = 16,
            model: str = biped.DEFAULT_MODEL, timestep: float = None, subspace: str = "slow",
            **params) -> dict:  # fmt: skip
  """The limit cycle of one gait on the mid-stance section (module docstring): the fixed point and
  |P(x*) - x*|, the fits at each difference size (R^2 overall and per basis direction, residual,
  radius with its bootstrap interval, multipliers) and the headline fit's convergence in pair
  count; the headline radius again from `settles` settles (settle_s + k s) and seeds; and the
  leading mode's amplitude ladder (poincare.leading_mode_ladder) with its zero-amplitude decay.
  The frequency adaptation is frozen after the settle (stability.frozen). timestep: the physics
  step and the controller's period together, s (None: the MJCF's): whether the map's noise floor
  shrinks with the step. subspace: "slow" fits the mechanics (Layout.slow), "full" every state
  component but phi_ref, the controller's too (are its states slaved?). A JSON-able dict."""
  if subspace not in ("slow", "full"):
    raise ValueError(f"subspace {subspace!r} is not allowed; allowed: slow, full")
  m, ix, mx, p = gait_at(model, timestep, reset, **params)
  out = dict(condition="reset" if reset else "no_reset", params=params, settle_s=settle_s, section="midswing")
  out["timestep_s"], out["subspace"] = float(m.opt.timestep), subspace
  lay = stability.layout(m, ix)
  mask = (lay.slow if subspace == "slow" else np.ones(len(lay.names), bool)) & (np.array(lay.names) != "phi_ref")
  p_map = stability.frozen(p)
  settle = lambda extra_s: settled(m, mx, ix, lay, p, settle_s + extra_s, mask)
  s0 = settle(0.0)
  if s0 is None:
    return dict(out, steady=False)
  Pn, x_star, basis = s0["Pn"], s0["x"], s0["basis"]
  fits = []
  for i, sigma in enumerate(sigmas):
    A, B, ok, off = poincare.basis_differences(
      Pn, x_star, lay.scale, basis, sigma, pairs, jax.random.PRNGKey(seed + i), lay.periodic, s0["ticks"]
    )
    f = fit(A[ok], B[ok], seed + i)
    f.update(sigma=sigma, pairs=int(ok.sum()), off_basis_rms=float(np.sqrt(np.mean(off[ok] ** 2))))
    f["data"] = dict(A=np.round(A[ok], 6).tolist(), B=np.round(B[ok], 6).tolist())  # for a refit without a rerun
    keep = ("pairs", "spectral_radius", "r2_overall", "outliers")
    f["by_pairs"] = [
      {k: v for k, v in dict(fit(A[ok][:n], B[ok][:n], seed), pairs=n).items() if k in keep}
      for n in PAIR_COUNTS if n <= ok.sum()
    ]  # fmt: skip
    fits.append(f)
  good = [f for f in fits if f["r2_overall"] >= R2_HEADLINE]
  head = min(good, key=lambda f: f["sigma"]) if good else max(fits, key=lambda f: f["r2_overall"])
  spread = [head["spectral_radius"]]
  for k in range(1, settles):
    sk = settle(float(k))
    if sk is None:
      spread.append(float("nan"))
      continue
    A, B, ok, _ = poincare.basis_differences(
      sk["Pn"], sk["x"], lay.scale, sk["basis"], head["sigma"], pairs, jax.random.PRNGKey(seed + 1000 * k),
      lay.periodic, sk["ticks"],
    )  # fmt: skip
    spread.append(fit(A[ok], B[ok], seed + k)["spectral_radius"])
  # the fit on the masked components in the state's units, for the leading mode's ladder
  s = np.asarray(lay.scale, np.float64)[mask]
  Jb = basis[mask] @ head["J"] @ basis[mask].T
  ladder = poincare.leading_mode_ladder(
    Pn, x_star, Jb * s[:, None] / s[None, :], mask, lay.scale, lay.periodic, amplitudes, strides, repeats,
    jax.random.PRNGKey(seed + 200),
  )  # fmt: skip
  t, ys, smooth, dirs = scan(Pn, x_star, basis, np.asarray(lay.scale), lay.periodic, seed + 300)
  yc = scan_c(m, ix, lay, p_map, s0["template"], s0["c"], np.asarray(x_star), dirs[0], t, basis)
  smooth["mujoco_c"] = dict(
    differences(yc[None]), returns=yc.tolist(), mjx_minus_c=float(np.nanmedian(np.abs(ys[0] - yc)))
  )
  y = np.asarray(Pn(x_star)[0])
  fp = float(np.linalg.norm((np.asarray(poincare.wrap(y - np.asarray(x_star), lay.periodic)) / lay.scale)[mask]))
  jitter = np.asarray(poincare.wrap(np.asarray(s0["xs"][1:]) - np.asarray(x_star), lay.periodic)) / lay.scale
  out.update(
    steady=True, phi_ref_section=s0["c"], contact=s0["info"], basis_size=int(basis.shape[1]),
    fitted=[n for n, k in zip(lay.names, mask) if k], fixed_point=[float(v) for v in x_star],
    fixed_point_residual=fp, jitter=float(np.sqrt(np.mean(np.sum(jitter[:, mask] ** 2, axis=1)))),
    stride_s=s0["ticks"] * m.opt.timestep, difference_size=head["sigma"], r2=head["r2"],
    r2_overall=head["r2_overall"], outliers=head["outliers"], all_pairs=head.get("all_pairs"),
    multipliers=head["multipliers"], spectral_radius=head["spectral_radius"],
    radius_p5_p95=head["radius_p5_p95"],
    settle_spread=dict(settles=settles, spectral_radius=spread, std=float(np.nanstd(spread))),
    zero_amplitude_decay=ladder.pop("zero_amplitude_decay"), amplitude_ladder=ladder,
    differences=[{k: v for k, v in f.items() if k not in ("J", "data", "radius_draws")} for f in fits],
    pairs_data=[dict(sigma=f["sigma"], **f["data"]) for f in fits],
    smoothness=dict(smooth, t=t.tolist(), returns=ys.tolist()),
    settings=dict(pairs=pairs, seed=seed, strides=strides, repeats=repeats, scale=dict(stability.SCALE)),
  )  # fmt: skip
  return out
