"""The walking limit cycle's stability: the return map at left heel strike and its multipliers.

The section is the control tick at which a left heel strike is counted (rollout.counted_strike);
the state on it is the full continuous state of robot and controller: MJX qpos without the forward
position, qvel, and the CPG's phi_ref, limb phases, limb frequencies and amplitudes and the DMPs'
y and z (`layout`). After the settle the frequency adaptation is frozen (K0 = 0): the map is that
of the gait at its adapted frequency; `with_frequency` adds omega_hat to the state with the
settled gain K0 / n, whose multiplier is the adaptation's (it tends to 1 as n grows).
"""

import dataclasses
import functools

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.core import biped, rollout
from mjxwalk.core.controller import ControllerParams
from mjxwalk.cycle import poincare
from mjxwalk.robot import gait

# Scales per kind of component, the units of the deviation norm and of the difference steps.
SCALE = dict(qpos=rollout.BAND_QPOS, qvel=rollout.BAND_QVEL, phase=rollout.BAND_PHASE, freq=0.25, amp=0.02, dmp_z=0.25)
SIGMAS = (0.1, 0.2, 0.4)  # sizes of the random differences tried, in units of SCALE per component
AMPLITUDES = (0.5, 1.0, 2.0, 4.0, 8.0)  # band units of the amplitude ladder's starts (poincare.amplitude_ladder)
JITTER_STRIDES = 8  # unpushed strides that give the fixed point (their mean) and the jitter about it
DECAY_PUSHES = ((3.0, 0.25), (-1.0, 0.4))  # (force N, s after the section's heel strike): the measured decay's
NO_STRIDE_S = 2.0  # s without the next left heel strike: no return (a fall)
TICK_TOL = 0.2  # a return more than this fraction off the unperturbed stride's ticks is another branch
REGULAR_SHARE = 0.9  # the headline fit: the largest difference size with this share of pairs on one branch


@dataclasses.dataclass(frozen=True)
class Layout:
  """Names, kinds, wrap mask and scales of the components of the section state (static)."""

  names: tuple
  kinds: tuple
  keep_qpos: tuple  # qpos addresses kept (all but the forward position)
  with_frequency: bool

  @property
  def periodic(self):
    return np.array([k == "phase" for k in self.kinds])

  @property
  def scale(self):
    return np.array([SCALE[k] for k in self.kinds], np.float32)

  @property
  def slow(self):
    """The mechanical state, phi_ref and omega_hat: what a stride carries over. The controller's
    other states relax within a stride by their own equations (limb phases at kappa_ref = 20 /s,
    the DMPs at alpha_z = 25 /s, the amplitudes at mu omega = 5.7 /s: by 1e-7, 1e-9 and 1e-2 over
    a 0.84 s stride), so their columns of the Jacobian are about 0."""
    return np.array([n.startswith(("qpos[", "qvel[")) or n in ("phi_ref", "omega_hat") for n in self.names])


def layout(m, ix: biped.Index, with_frequency: bool = False) -> Layout:
  """The section state's components for model m."""
  keep = tuple(i for i in range(m.nq) if i != ix.root_x)
  names = [f"qpos[{i}]" for i in keep] + [f"qvel[{i}]" for i in range(m.nv)] + ["phi_ref"]
  kinds = ["qpos"] * len(keep) + ["qvel"] * m.nv + ["phase"]
  for field, kind in (("phi", "phase"), ("omega", "freq"), ("r", "amp"), ("y", "qpos"), ("z", "dmp_z")):
    names += [f"{field}[{j}]" for j in range(len(ix.q))]  # one per joint
    kinds += [kind] * len(ix.q)
  names, kinds = names + ["omega_hat"] * with_frequency, kinds + ["freq"] * with_frequency
  return Layout(tuple(names), tuple(kinds), keep, with_frequency)


def get_state(lay: Layout, carry):
  """The section state x (D,) of a (ControllerState, mjx.Data) carry."""
  cs, d = carry
  c = cs.cpg
  parts = [d.qpos[np.array(lay.keep_qpos)], d.qvel, c.phi_ref[None], c.phi, c.omega, c.r, cs.dmp.y, cs.dmp.z]
  if lay.with_frequency:
    parts.append(c.omega_hat[None])
  return jnp.concatenate(parts)


def set_state(lay: Layout, carry, x):
  """The carry with its section-state components replaced by x (the rest, times and counters, kept)."""
  cs, d = carry
  nk, nv = len(lay.keep_qpos), d.qvel.shape[0]
  qpos = d.qpos.at[np.array(lay.keep_qpos)].set(x[:nk])
  qvel = x[nk : nk + nv]
  o = nk + nv
  c = cs.cpg.replace(phi_ref=x[o], phi=x[o + 1 : o + 5], omega=x[o + 5 : o + 9], r=x[o + 9 : o + 13])
  if lay.with_frequency:
    c = c.replace(omega_hat=x[o + 21])
  dm = cs.dmp.replace(y=x[o + 13 : o + 17], z=x[o + 17 : o + 21])
  return cs.replace(cpg=c, dmp=dm), d.replace(qpos=qpos, qvel=qvel)


def left_strike(old, new):
  """The section's event: a counted heel strike of the left leg on this tick."""
  return rollout.counted_strike(old[0], new[0]) & (new[0].cpg.last_leg == biped.LEFT)


def stepper(mx, ix, p: ControllerParams, push: rollout.Push = None):
  """step(carry) -> carry: one control tick and physics step (with `push`, default none)."""
  push = rollout.no_push() if push is None else push

  def step(carry):
    cs, d, _, _ = rollout.physics_tick(mx, ix, p, carry[0], carry[1], push)
    return cs, d

  return step


def frozen(p: ControllerParams) -> ControllerParams:
  """p with the frequency adaptation switched off (K0 = 0): the map of the adapted gait."""
  return p.replace(cpg=p.cpg.replace(K0=jnp.zeros_like(p.cpg.K0)))


@functools.partial(jax.jit, static_argnames=("ix", "lay", "max_ticks"))
def _return(mx, ix, lay: Layout, max_ticks: int, p: ControllerParams, template, x, push):
  """The return map's one evaluation (every array an argument: one program for every gait)."""
  return poincare.return_map(
    stepper(mx, ix, p, push),
    left_strike,
    lambda c: get_state(lay, c),
    lambda c, x: set_state(lay, c, x),
    template,
    max_ticks,
  )(x)


def section_map(mx, ix, p: ControllerParams, lay: Layout, template, timestep: float):
  """The jitted return map P(x, push) -> (x', ticks, found) of gait p from the section carry
  `template` (push: a rollout.Push, its t_start in the template's clock)."""
  return functools.partial(_return, mx, ix, lay, int(round(NO_STRIDE_S / timestep)), p, template)


@functools.partial(jax.jit, static_argnames=("ix", "max_ticks"))
def _first_strike(mx, ix, p, carry, max_ticks: int):
  return poincare.first_event(stepper(mx, ix, p), left_strike, carry, max_ticks)


def settled_section(m, mx, ix, p: ControllerParams, settle_s: float):
  """(carry at the first left heel strike after settle_s of walking from the default start,
  fell) for gait p (its frequency adapting meanwhile)."""
  cs, qpos, qvel = gait.start(m, p)
  d = rollout.put_data(m, qpos, qvel)
  n = int(round(settle_s / m.opt.timestep))
  sm, cs, d, _ = rollout.rollout(mx, ix, p, cs, d, rollout.no_push(), n_steps=n, max_strikes=8)
  carry, _, found = _first_strike(mx, ix, p, (cs, d), int(NO_STRIDE_S / m.opt.timestep))
  return carry, bool(sm.fell) or not bool(found)


def stride_iterates(P, x, push, n: int, periodic):
  """(n + 1, D) section states: x, the state after the stride with `push`, then n - 1 unpushed
  strides (phases continuous); (n,) found; (n,) ticks of each stride. Vmappable over x and push."""

  def one(carry, k):
    x = carry
    y, ticks, found = P(x, push.replace(force=jnp.where(k == 0, push.force, 0.0)))
    y = x + poincare.wrap(y - x, periodic)
    return y, (y, found, ticks)

  _, (ys, found, ticks) = jax.lax.scan(one, x, jnp.arange(n))
  return jnp.concatenate([x[None], ys]), found, ticks


def _transients(P, starts, push: rollout.Push, strides: int):
  """stride_iterates from each start with each push (both batched alike; P: a section_map)."""
  mx, ix, lay, max_ticks, p, template = P.args
  return _transients_jit(mx, ix, lay, max_ticks, p, template, starts, push, strides)


@functools.partial(jax.jit, static_argnames=("ix", "lay", "max_ticks", "strides"))
def _transients_jit(mx, ix, lay, max_ticks, p, template, starts, push, strides):
  P = lambda x, pu: _return(mx, ix, lay, max_ticks, p, template, x, pu)
  return jax.vmap(lambda x0, pu: stride_iterates(P, x0, pu, strides, lay.periodic))(starts, push)


def measured_decay(P, lay: Layout, x, pushes, strides: int, repeats: int, key, ticks: float, spread: float = 0.05,
                   transients=None):  # fmt: skip
  """The per-stride decay of each push's transient (pushes: a list of rollout.Push), measured
  directly and averaged over `repeats` starts a little apart (x plus spread * SCALE noise): each
  pushed run is compared with the unpushed run from its own start, the (D,) deviations (in SCALE
  units) are averaged over the starts, and the geometric rate of the mean's norm is fitted while
  it stays above three standard errors (the gait's own jitter, which the average shrinks by
  sqrt(repeats)). A run with a stride more than TICK_TOL off the unperturbed one's `ticks` (a
  skipped or an extra heel strike: another branch of the map) is left out, with its pair. Each
  pushed run shares a batch with its pair (poincare.in_paired_batches; transients: the runner;
  None: _transients, for P a section_map). A list, per push, of (rate, mean deviation norm
  (strides + 1,), its floor (strides + 1,), runs used)."""
  scale, k = jnp.asarray(lay.scale), len(pushes)
  starts = x + spread * scale * jax.random.normal(key, (repeats, x.shape[0]))
  batch = jax.tree.map(lambda *a: jnp.repeat(jnp.stack(a), repeats, 0), *pushes, pushes[0].replace(force=jnp.zeros(())))
  run = lambda s, pu: (transients or _transients)(P, s, pu, strides)
  xs, found, n_ticks = poincare.in_paired_batches(run, k + 1, repeats, jnp.tile(starts, (k + 1, 1)), batch)
  xs = xs.reshape((k + 1, repeats) + xs.shape[1:])
  ok = (found & (np.abs(n_ticks - ticks) <= TICK_TOL * ticks)).all(axis=1).reshape(k + 1, repeats)
  out = []
  for i in range(k):
    use = ok[i] & ok[k]
    dev = np.asarray(poincare.wrap(xs[i] - xs[k], lay.periodic) / scale)[use]  # (R, K + 1, D)
    if dev.shape[0] < 2:
      out.append((float("nan"), np.full(strides + 1, np.nan), np.full(strides + 1, np.nan), int(use.sum())))
      continue
    mean = np.linalg.norm(dev.mean(axis=0), axis=-1)
    floor = 3.0 * np.sqrt(np.sum(dev.var(axis=0, ddof=1), axis=-1) / dev.shape[0])
    out.append((poincare.decay_per_stride(mean, floor, skip=1)[0], mean, floor, int(use.sum())))
  return out


@functools.partial(jax.jit, static_argnames=("ix", "lay", "ticks"))
def strobe_jacobian(mx, ix, p: ControllerParams, lay: Layout, template, x, ticks: int):
  """jax.jacfwd of the map that steps `ticks` control ticks from state x (no event): the derivative
  through MJX with every event held at its tick. Its multipliers are the return map's where that
  map is smooth, plus one near 1 (the orbit's own direction)."""
  step = stepper(mx, ix, p)

  def strobe(x):
    carry = jax.lax.fori_loop(0, ticks, lambda _, c: step(c), set_state(lay, template, x))
    return get_state(lay, carry)

  return jax.jacfwd(strobe)(x)


def spectrum(J):
  """(multipliers [[re, im], ...] largest first, spectral radius) of a Jacobian."""
  ev = poincare.multipliers(J)
  return [[float(e.real), float(e.imag)] for e in ev], float(np.abs(ev[0]))


def _fits(Pn, lay: Layout, x, sigmas, pairs: int, seed: int, ticks: float, mask):
  """The least-squares Jacobian at each difference size on the components `mask`: a list of
  dicts, J included."""
  out = []
  for i, sigma in enumerate(sigmas):
    A, B, found = poincare.random_differences(
      Pn, x, lay.scale, sigma, pairs, jax.random.PRNGKey(seed + i), lay.periodic, ticks, TICK_TOL, mask
    )
    J, res = poincare.fit_jacobian(A[found], B[found], lay.scale[mask])
    r2 = poincare.r_squared(A[found], B[found], J, lay.scale[mask])
    mult, rad = spectrum(J)
    std, p5, p95 = poincare.bootstrap_radius(A[found], B[found], 200, seed + i)
    out.append(
      dict(
        sigma=sigma,
        pairs=int(found.sum()),
        residual=res,
        r2=[float(v) for v in r2],  # per fitted component (poincare.r_squared)
        spectral_radius=rad,
        radius_std=std,
        radius_p5_p95=[p5, p95],
        multipliers=mult,
        J=J,
      )
    )
  return out


def _fixed_point(mx, ix, p_map, lay: Layout, carry, timestep: float):
  """(P, P unpushed, the JITTER_STRIDES iterates from the settled carry, their mean x*, each
  iterate's stride in ticks) of one settled gait."""
  P = section_map(mx, ix, p_map, lay, carry, timestep)
  Pn = lambda x: P(x, rollout.no_push())
  xs, _ = poincare.iterate(Pn, get_state(lay, carry), JITTER_STRIDES, lay.periodic)
  return P, Pn, xs, xs[1:].mean(axis=0), np.asarray(jax.vmap(Pn)(xs[1:])[1])


def analyse(
  reset: bool = True,
  settle_s: float = 20.0,
  sigmas=SIGMAS,
  pairs: int = 256,
  repeats: int = 16,
  strides: int = 16,
  seed: int = 0,
  decay_pushes=DECAY_PUSHES,
  duration_s: float = 0.1,
  amplitudes=AMPLITUDES,
  settles: int = 1,
  jacfwd: bool = True,
  adaptation: str = "auto",
  subspace: str = "slow",
  model: str = biped.DEFAULT_MODEL,
  **params,
) -> dict:
  """The limit cycle of one gait (condition reset or no_reset, CPG params): its fixed point at left
  heel strike, the multipliers of the least-squares Jacobian at each difference size in `sigmas`
  (`pairs` random directions each; the headline: the largest size at which REGULAR_SHARE of the
  pairs return on the unperturbed branch, else the smallest), the decay of push transients
  measured directly (`repeats` starts per push, `strides` strides), and the multipliers of
  jax.jacfwd through MJX over one stride. adaptation: "frozen" (K0 = 0 after the settle, the
  annealed gain's limit), "live" (omega_hat in the state, the gain K0 / n**anneal running on) or
  "auto" (live for a constant gain, anneal = 0 and K0 > 0; else frozen). subspace: "slow" fits
  the Jacobian on Layout.slow (fewer unknowns, less noise), "full" on the whole state. A JSON-able
  dict."""
  if subspace not in ("slow", "full"):
    raise ValueError(f"subspace {subspace!r} is not allowed; allowed: slow, full")
  m = biped.load_model(model)
  ix = biped.Index.of(m)
  mx = rollout.put_model(m)
  p = gait.model_params(m, model, reset=1.0 if reset else 0.0, **params)
  if adaptation == "auto":
    adaptation = "live" if float(p.cpg.anneal) == 0.0 and float(p.cpg.K0) > 0.0 else "frozen"
  if adaptation not in ("frozen", "live"):
    raise ValueError(f"adaptation {adaptation!r} is not allowed; allowed: auto, frozen, live")
  out = dict(condition="reset" if reset else "no_reset", params=params, settle_s=settle_s, adaptation=adaptation)
  carry, fell = settled_section(m, mx, ix, p, settle_s)
  if fell:
    return dict(out, steady=False)
  lay = layout(m, ix, with_frequency=adaptation == "live")
  p_map = frozen(p) if adaptation == "frozen" else p
  P, Pn, xs, x_star, ticks = _fixed_point(mx, ix, p_map, lay, carry, m.opt.timestep)
  jitter = float(np.sqrt(np.mean(np.sum(((np.asarray(xs[1:]) - np.asarray(x_star)) / lay.scale) ** 2, axis=1))))
  mask = lay.slow if subspace == "slow" else np.ones(len(lay.names), bool)
  fits = _fits(Pn, lay, x_star, sigmas, pairs, seed, float(ticks.mean()), mask)
  regular = [f for f in fits if f["pairs"] >= REGULAR_SHARE * pairs]
  head = max(regular, key=lambda f: f["sigma"]) if regular else min(fits, key=lambda f: f["sigma"])
  t0 = float(carry[1].time)
  f = lambda v: jnp.asarray(v, jnp.float32)
  pushes = [rollout.Push(force=f(force), t_start=f(t0 + off), duration=f(duration_s)) for force, off in decay_pushes]
  measured = measured_decay(
    P, lay, x_star, pushes, strides, repeats, jax.random.PRNGKey(seed + 100), float(ticks.mean())
  )
  decays = [
    dict(force_N=float(f_), offset_s=float(o_), rate=rate, deviation=mean.tolist(), floor=floor.tolist(), runs=n)
    for (f_, o_), (rate, mean, floor, n) in zip(decay_pushes, measured)
  ]
  rates = [d["rate"] for d in decays if np.isfinite(d["rate"])]
  spread = [head["spectral_radius"]]
  for k in range(1, settles):  # the headline fit again from other settles (k s longer) and seeds
    carry_k, fell_k = settled_section(m, mx, ix, p, settle_s + k)
    if fell_k:
      spread.append(float("nan"))
      continue
    _, Pn_k, _, x_k, t_k = _fixed_point(mx, ix, p_map, lay, carry_k, m.opt.timestep)
    fit_k = _fits(Pn_k, lay, x_k, (head["sigma"],), pairs, seed + 1000 * k, float(t_k.mean()), mask)
    spread.append(fit_k[0]["spectral_radius"])
  key = jax.random.PRNGKey(seed + 200)
  ladder = poincare.leading_mode_ladder(
    Pn, x_star, head["J"], mask, lay.scale, lay.periodic, amplitudes, strides, repeats, key
  )
  y_star = np.asarray(Pn(x_star)[0])  # |P(x*) - x*| in band units: how fixed the fixed point is
  fp_residual = float(np.linalg.norm(np.asarray(poincare.wrap(y_star - np.asarray(x_star), lay.periodic)) / lay.scale))
  out.update(
    r2=head["r2"],
    fixed_point_residual=fp_residual,
    zero_amplitude_decay=ladder.pop("zero_amplitude_decay"),
    settle_spread=dict(
      settles=settles, spectral_radius=spread, std=float(np.nanstd(spread)) if settles > 1 else float("nan")
    ),
    amplitude_ladder=ladder,
    steady=True,
    state=list(lay.names),
    fixed_point=[float(v) for v in x_star],
    stride_s=float(ticks.mean() * m.opt.timestep),
    ticks_per_stride=[int(ticks.min()), int(ticks.max())],
    jitter=jitter,
    multipliers=head["multipliers"],
    spectral_radius=head["spectral_radius"],
    difference_size=head["sigma"],
    subspace=subspace,
    fitted=[n for n, k in zip(lay.names, mask) if k],
    jacobian=head["J"].tolist(),
    differences=[{k: v for k, v in f.items() if k != "J"} for f in fits],
    measured_decay_per_stride=float(np.median(rates)) if rates else float("nan"),
    decay_pushes=decays,
    settings=dict(pairs=pairs, repeats=repeats, strides=strides, seed=seed, duration_s=duration_s, scale=dict(SCALE)),
  )
  if jacfwd:
    J = np.asarray(strobe_jacobian(mx, ix, p_map, lay, carry, x_star, int(round(ticks.mean()))))
    mult, _ = spectrum(J)
    ev = np.array([complex(*z) for z in mult])
    k1 = int(np.argmin(np.abs(ev - 1.0)))
    out["jacfwd"] = dict(
      multipliers=mult,
      orbit_multiplier=[float(ev[k1].real), float(ev[k1].imag)],
      spectral_radius_off_orbit=float(np.abs(np.delete(ev, k1)).max()),
    )
  return out


def radius_map(k0s, alphas, anneal: float = 1.0, **kwargs) -> list:
  """analyse() (reset on) at every (K0, alpha): a list of rows with K0, alpha, anneal, steady,
  spectral_radius, its bootstrap spread, measured_decay_per_stride and stride_s."""
  rows = []
  for k0 in k0s:
    for alpha in alphas:
      r = analyse(reset=True, jacfwd=False, K0=float(k0), alpha=float(alpha), anneal=float(anneal), **kwargs)
      head = next((d for d in r.get("differences", []) if d["sigma"] == r.get("difference_size")), {})
      rows.append(
        dict(
          K0=float(k0),
          alpha=float(alpha),
          anneal=float(anneal),
          steady=r["steady"],
          adaptation=r["adaptation"],
          spectral_radius=r.get("spectral_radius", float("nan")),
          radius_std=head.get("radius_std", float("nan")),
          measured_decay_per_stride=r.get("measured_decay_per_stride", float("nan")),
          stride_s=r.get("stride_s", float("nan")),
        )
      )
  return rows
