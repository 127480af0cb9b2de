"""The limit cycle's numbers against the tolerated push over a design of gaits: do the mid-stance
return map's spectral radius and the measured decay of a push's transient rank gaits by the push
they tolerate, as gsn_map asks of the gait sensitivity norm?

It reads a gsn-map result (gsn_map.analyse: each gait's K0, alpha and kappa_ref on a robot with
reset, its tolerance bisected far above any tolerance of the robot, its small-impulse GSN) and,
for each gait that walks with a GSN, with the solver its tolerance was bisected with
(scoring.SOLVER) and at the robot's own step:

- the mid-stance section after SETTLE_S (midswing.settled) and the map fitted there on the contact
  basis (midswing's fit, outliers trimmed) at the first of SIGMAS whose fit reaches
  midswing.R2_HEADLINE (midswing.analyse's headline rule; else the best): the spectral radius, the
  fit's R^2 and its bootstrap radii over the pairs (midswing.fit's);
- the measured decay: stability.measured_decay on this section for PUSHES (the GSN's largest
  impulses, each paired with the unpushed run from its own start), the median of their rates;
- Spearman's rho of the radius, the decay and the GSN with the size of the mean tolerated push,
  over the gaits whose fit reaches midswing.R2_HEADLINE, with a bootstrap 95 % interval over the
  gaits in which each gait's radius is also drawn from its own bootstrap (the radius's uncertainty
  carried into the interval), the permutation p, and within the lower and upper half of alpha."""

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.core import biped, rollout
from mjxwalk.cycle import gsn_map, midswing, poincare, stability
from mjxwalk.robot import gait
from mjxwalk.search import scoring

SIGMAS = (0.2, 0.4)  # band units, tried in turn: at 1 kHz the default gait's fit reaches R^2 0.8 from 0.2
PAIRS = 256  # difference pairs a gait (two batches of poincare.PAIR_CHUNK)
PUSHES = ((1.0, 0.1), (-1.0, 0.1))  # (force N, s after the section), 0.1 s long: the GSN's largest
REPEATS = 16  # starts per push of the measured decay
STRIDES = 8  # strides each transient is followed
SETTLE_S = 20.0  # s walked before the section
METRICS = ("spectral_radius", "decay_per_stride", "gsn")


def gait_cycle(m, mx, ix, lay, p, sigmas=SIGMAS, pairs: int = PAIRS, pushes=PUSHES, repeats: int = REPEATS,
               strides: int = STRIDES, settle_s: float = SETTLE_S, seed: int = 0) -> dict:  # fmt: skip
  """One gait's (controller params p) radius, its fit's R^2 and bootstrap, and its measured decay
  on the mid-stance section (module docstring). A JSON-able dict; steady False where it fell."""
  mask = lay.slow & (np.array(lay.names) != "phi_ref")
  s = midswing.settled(m, mx, ix, lay, p, settle_s, mask)
  if s is None:
    return dict(steady=False)
  tried = []
  for k, sigma in enumerate(sigmas):
    A, B, ok, _ = poincare.basis_differences(
      s["Pn"], s["x"], lay.scale, s["basis"], sigma, pairs, jax.random.PRNGKey(seed + k), lay.periodic, s["ticks"]
    )
    fit = midswing.fit(A[ok], B[ok], seed + k)
    tried.append((fit, A[ok], sigma))
    if fit["r2_overall"] >= midswing.R2_HEADLINE:
      break
  passed = tried[-1][0]["r2_overall"] >= midswing.R2_HEADLINE  # the loop stops at the first that passes
  fit, A, sigma = tried[-1] if passed else max(tried, key=lambda t: t[0]["r2_overall"])
  t0 = float(s["template"][1].time)
  f32 = lambda v: jnp.asarray(v, jnp.float32)
  push = [rollout.Push(force=f32(f), t_start=f32(t0 + off), duration=f32(0.1)) for f, off in pushes]
  measured = stability.measured_decay(s["P"], lay, s["x"], push, strides, repeats, jax.random.PRNGKey(seed + 100),
                                      s["ticks"], transients=midswing.transients)  # fmt: skip
  rates = np.array([r[0] for r in measured])
  return dict(
    steady=True, stride_s=s["ticks"] * float(m.opt.timestep), sigma=sigma, pairs=len(A), outliers=fit["outliers"],
    fits=[dict(sigma=t[2], r2_overall=t[0]["r2_overall"], spectral_radius=t[0]["spectral_radius"]) for t in tried],
    spectral_radius=fit["spectral_radius"], r2_overall=fit["r2_overall"], radius_p5_p95=fit["radius_p5_p95"],
    radius_draws=[round(float(v), 5) for v in fit["radius_draws"]],
    decay_per_stride=float(np.median(rates[np.isfinite(rates)])) if np.isfinite(rates).any() else float("nan"),
    decay_rates=[float(v) for v in rates], decay_runs=[int(r[3]) for r in measured],
  )  # fmt: skip


def walking(gsn_doc: dict) -> list:
  """The rows of a gsn-map result whose gait walks with a GSN, each with its index in the design."""
  return [dict(r, index=i) for i, r in enumerate(gsn_doc["rows"]) if r["steady"] and np.isfinite(r["gsn"])]


def params(row: dict, name: str = biped.DEFAULT_MODEL):
  """(model, controller params) of a gsn-map row's gait, with reset, on the searches' solver."""
  m = biped.load_model(name, **scoring.SOLVER)
  with gait.on_host():
    p = gait.model_params(m, name, reset=1.0, **{k: row[k] for k in gsn_map.DESIGN})
  return m, p


def with_draws(draws, y, n_boot: int = 2000, seed: int = 0):
  """A percentile bootstrap 95 % interval of Spearman's rho of x with y that carries x's own
  uncertainty: each resample draws the pairs with replacement and each drawn pair's x from its
  row of draws (n, S), e.g. a radius's bootstrap over its difference pairs."""
  draws, y = np.asarray(draws, float), np.asarray(y, float)
  rng = np.random.default_rng(seed)
  n, k = draws.shape
  if n < 4:
    return [float("nan")] * 2
  boot = []
  for _ in range(n_boot):
    i = rng.integers(0, n, n)
    boot.append(gsn_map.spearman(draws[i, rng.integers(0, k, n)], y[i]))
  return [float(v) for v in np.nanpercentile(boot, [2.5, 97.5])]


def correlations(rows: list, seed: int = 0, r2_min: float = midswing.R2_HEADLINE, n_boot: int = 2000) -> dict:
  """Spearman's rho of each of METRICS with the size of the mean forward and backward tolerated
  push (gsn_map.correlate: the bootstrap over gaits and the permutation p), over the rows that
  walk with a fit of R^2 r2_min or more, and within the lower and upper half of their alpha; the
  radius's also with its draws (with_draws: `ci95_with_radius_uncertainty`)."""
  use = [r for r in rows if r.get("steady") and np.isfinite(r.get("spectral_radius", np.nan))]
  use = [r for r in use if r["r2_overall"] >= r2_min]
  mid = float(np.median([r["alpha"] for r in use])) if use else float("nan")
  low, high = [r for r in use if r["alpha"] < mid], [r for r in use if r["alpha"] >= mid]
  strata = dict(all=use, alpha_low=low, alpha_high=high)
  out = {}
  for metric in METRICS:
    for d in ("forward", "backward"):
      for name, rs in strata.items():
        y = [abs(r[f"mean_{d}_N"]) for r in rs]
        c = gsn_map.correlate([r[metric] for r in rs], y, n_boot, seed)
        if metric == "spectral_radius" and rs:
          c["ci95_with_radius_uncertainty"] = with_draws([r["radius_draws"] for r in rs], y, n_boot, seed)
        out.setdefault(metric, {}).setdefault(d, {})[name] = c
  radius_gsn = gsn_map.correlate([r["spectral_radius"] for r in use], [r["gsn"] for r in use], n_boot, seed)
  return dict(correlation=out, radius_vs_gsn=radius_gsn, alpha_split=mid, fitted=len(use), r2_min=r2_min)
