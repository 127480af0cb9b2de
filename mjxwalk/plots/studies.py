"""Figures of parameter studies: gait and robustness heat maps over K0 x alpha, and the period
and robustness against alpha."""

import numpy as np

from mjxwalk.base.paper import CHOICE as PAPER_CHOICE
from mjxwalk.plots.common import plt, save

STUDY_PANELS = (
  ("period_s", "step period [s]", "viridis"),
  ("speed_mps", "speed [m/s]", "viridis"),
  ("omega_hat", "omega_hat at the end [rad/s]", "viridis"),
  ("steps_to_converge", "steps to converge", "magma_r"),
  ("mean_forward_N", "mean tolerated forward [N]", "plasma"),
  ("mean_backward_N", "mean tolerated backward [N]", "plasma_r"),
)


def _study_facets(rows):
  """Facets of a study: (condition, anneal, omega0) combinations present, in order."""
  key = lambda r: (r["condition"], r.get("anneal", 1.0), r.get("omega0", 5.71))
  return sorted({key(r) for r in rows}, key=lambda k: (k[0] != "reset", -k[1], k[2])), key


def _heatmap_cells(ax, g, steady, cmap, vmin, vmax):
  """g (K0, alpha) drawn with its values written in; cells without a steady gait hatched."""
  im = ax.imshow(np.where(steady, g, np.nan), origin="lower", aspect="auto", cmap=cmap, vmin=vmin, vmax=vmax)
  for a in range(g.shape[0]):
    for b in range(g.shape[1]):
      if not steady[a, b]:
        ax.add_patch(plt.Rectangle((b - 0.5, a - 0.5), 1, 1, fill=False, hatch="xx", color="0.6", lw=0))
      elif np.isfinite(g[a, b]):
        rgb = im.cmap(im.norm(g[a, b]))[:3]
        dark = 0.3 * rgb[0] + 0.59 * rgb[1] + 0.11 * rgb[2] <= 0.5
        text = f"{g[a, b]:.2f}" if abs(g[a, b]) < 10 else f"{g[a, b]:.0f}"
        ax.text(b, a, text, ha="center", va="center", fontsize=6, color="w" if dark else "k")
  return im


def _ring_paper_choice(ax, k0s, alphas):
  """The paper's K0 and alpha ringed in red, where the grid holds them."""
  if PAPER_CHOICE["K0"] in k0s and PAPER_CHOICE["alpha"] in alphas:
    at = (alphas.index(PAPER_CHOICE["alpha"]) - 0.5, k0s.index(PAPER_CHOICE["K0"]) - 0.5)
    ax.add_patch(plt.Rectangle(at, 1, 1, fill=False, ec="red", lw=2))


def study_heatmaps(rows, path_png: str, title: str = ""):
  """One heatmap per metric (rows) and facet (columns: condition, anneal, omega0), K0 against
  alpha; hatched cells: no steady gait; the paper's choice (K0 0.05, alpha 0.8) ringed."""
  facets, key = _study_facets(rows)
  k0s = sorted({r.get("K0", PAPER_CHOICE["K0"]) for r in rows})
  alphas = sorted({r.get("alpha", PAPER_CHOICE["alpha"]) for r in rows})
  fig, axes = plt.subplots(
    len(STUDY_PANELS),
    len(facets),
    figsize=(2.9 * len(facets) + 1.2, 2.3 * len(STUDY_PANELS)),
    squeeze=False,
    constrained_layout=True,
  )
  for i, (metric, label, cmap) in enumerate(STUDY_PANELS):
    grids = []
    for f in facets:
      g = np.full((len(k0s), len(alphas)), np.nan)
      steady = np.zeros_like(g, bool)
      for r in rows:
        if key(r) == f:
          a, b = k0s.index(r.get("K0", PAPER_CHOICE["K0"])), alphas.index(r.get("alpha", PAPER_CHOICE["alpha"]))
          g[a, b], steady[a, b] = r[metric], r["steady"]
      grids.append((g, steady))
    vals = np.concatenate([g[s & np.isfinite(g)] for g, s in grids]) if grids else np.array([])
    vmin, vmax = (np.nanmin(vals), np.nanmax(vals)) if vals.size else (0, 1)
    if vmax - vmin < 1e-9:  # one value everywhere: one colour, not the ends of the map
      vmin, vmax = vmin - 0.5, vmax + 0.5
    for j, (f, (g, steady)) in enumerate(zip(facets, grids)):
      ax = axes[i, j]
      im = _heatmap_cells(ax, g, steady, cmap, vmin, vmax)
      if f[0] == "reset" and abs(f[1] - PAPER_CHOICE["anneal"]) < 1e-9:
        _ring_paper_choice(ax, k0s, alphas)
      ax.set_xticks(range(len(alphas)), [f"{a:g}" for a in alphas], fontsize=7)
      ax.set_yticks(range(len(k0s)), [f"{k:g}" for k in k0s], fontsize=7)
      if i == 0:
        ax.set_title(
          f"{f[0]}, {'K = K0/n' if f[1] == 1 else ('K = K0 (constant)' if f[1] == 0 else f'K = K0/n^{f[1]:g}')}"
          + (f", omega0 {f[2]:g}" if len({x[2] for x in facets}) > 1 else ""),
          fontsize=8,
        )
      if i == len(STUDY_PANELS) - 1:
        ax.set_xlabel("alpha [rad]")
      if j == 0:
        ax.set_ylabel("K0")
    fig.colorbar(im, ax=axes[i, :], shrink=0.9, label=label)
  fig.suptitle(
    title or "Parameter study (red: the paper's K0 = 0.05, alpha = 0.8; hatched: no steady gait)", fontsize=10
  )
  save(fig, path_png)


def period_vs_alpha(rows, path_png: str, title: str = ""):
  """Step period (and mean tolerated forces) against alpha, one line per K0 (reset, anneal 1), at
  the study's most common omega0 (its robot's own when the study does not vary it)."""
  omegas = [round(float(r.get("omega0", 5.71)), 6) for r in rows]
  omega0 = max(set(omegas), key=omegas.count) if omegas else 5.71
  at = lambda r, cond: (
    r["condition"] == cond and abs(r.get("anneal", 1.0) - 1.0) < 1e-9 and abs(r.get("omega0", 5.71) - omega0) < 1e-6
  )
  sel = [r for r in rows if at(r, "reset")]
  noreset = [r for r in rows if at(r, "no_reset")]
  k0s = sorted({r.get("K0", PAPER_CHOICE["K0"]) for r in sel})
  fig, axes = plt.subplots(1, 3, figsize=(13, 3.8), constrained_layout=True)
  colors = plt.cm.viridis(np.linspace(0, 0.9, max(len(k0s), 1)))
  for metric, ax, label in zip(
    ("period_s", "mean_forward_N", "mean_backward_N"),
    axes,
    ("step period [s]", "mean tolerated forward [N]", "mean tolerated backward [N]"),
  ):
    for k0, c in zip(k0s, colors):
      rs = sorted([r for r in sel if r.get("K0", PAPER_CHOICE["K0"]) == k0], key=lambda r: r.get("alpha", 0.8))
      a = np.array([r.get("alpha", PAPER_CHOICE["alpha"]) for r in rs])
      v = np.array([r[metric] if r["steady"] else np.nan for r in rs])
      ax.plot(a, v, "o-", color=c, ms=3, label=f"K0 = {k0:g}")
    nr = [r[metric] for r in noreset if r["steady"] and abs(r.get("K0", 0.05) - PAPER_CHOICE["K0"]) < 1e-9]
    if nr:
      ax.axhline(float(np.median(nr)), color="k", ls=":", label="no reset (K0 0.05)")
    ax.axvline(PAPER_CHOICE["alpha"], color="red", lw=0.8, alpha=0.6)
    ax.set_xlabel("alpha [rad]")
    ax.set_ylabel(label)
    ax.grid(alpha=0.3)
  axes[0].legend(fontsize=7)
  fig.suptitle(
    title or "Reset offset alpha: period and robustness (reset, K = K0/n; red line: the paper's alpha)", fontsize=10
  )
  save(fig, path_png)


def swept_parameter(groups) -> str:
  """The one parameter that varies across a sweep's summary.json groups; ValueError unless one does."""
  names = sorted({k for g in groups for k in g["params"]})
  varying = [n for n in names if len({g["params"].get(n) for g in groups}) > 1]
  if len(varying) != 1:
    raise ValueError(
      f"the sweep varies {len(varying)} parameters ({', '.join(varying) or 'none'}); this figure needs one"
    )
  return varying[0]


def means_vs_param(sweeps, path_png: str, title: str = ""):
  """The mean tolerated force per condition and direction against each sweep's one swept parameter
  (sweeps: a list of summary.json groups lists, each group with params, condition, direction,
  mean_tolerated_N; one column each, e.g. one axis each around a robot), the paper's means dotted;
  forward above, backward below. ValueError unless each sweep varies exactly one parameter."""
  from mjxwalk.base import paper
  from mjxwalk.plots.common import COND_STYLE

  names = [swept_parameter(groups) for groups in sweeps]
  n = len(sweeps)
  cols = min(n, 5)  # a row of at most 5 sweeps, each a forward and a backward panel
  blocks = -(-n // cols)
  size = (2.2 + 3.3 * cols if n > 1 else 6.5, 6 * blocks)
  fig, axes = plt.subplots(2 * blocks, cols, figsize=size, sharey="row", constrained_layout=True, squeeze=False)
  for i in range(n, blocks * cols):
    for r in (0, 1):
      axes[2 * (i // cols) + r, i % cols].set_axis_off()
  for i, (groups, name) in enumerate(zip(sweeps, names)):
    pair = axes[2 * (i // cols) : 2 * (i // cols) + 2, i % cols]
    xs = np.array(sorted({g["params"][name] for g in groups}), float)
    for ax, d in zip(pair, ("forward", "backward")):
      for cond, style in COND_STYLE.items():
        key = lambda g: g["params"][name]
        sel = sorted((g for g in groups if g["condition"] == cond and g["direction"] == d), key=key)
        x = np.array([g["params"][name] for g in sel], float)
        v = [abs(g["mean_tolerated_N"]) if g["mean_tolerated_N"] is not None else np.nan for g in sel]
        ax.plot(x, np.array(v, float), marker=style["marker"], color=style["color"], label=style["label"])
        ax.axhline(abs(paper.TOLERANCE[cond][d]), color=style["color"], ls=":", lw=1.0)
      if i % cols == 0:
        ax.set_ylabel(f"mean tolerated {d} push [N]")
      ax.set_xscale("log" if xs[0] > 0 and xs[-1] / xs[0] >= 8 else "linear")
      ax.set_xticks(xs, [f"{v:.3g}" for v in xs] if d == "backward" else [], minor=False)
      ax.xaxis.set_minor_locator(plt.NullLocator())
      ax.grid(alpha=0.3)
    pair[1].set_xlabel(name)
  for r in (0, 1):  # one scale for every forward panel, and one for every backward panel
    used = [axes[2 * (i // cols) + r, i % cols] for i in range(n)]
    lo, hi = min(ax.get_ylim()[0] for ax in used), max(ax.get_ylim()[1] for ax in used)
    for ax in used:
      ax.set_ylim(lo, hi)
  axes[0, 0].legend(fontsize=8, title="dotted: the paper's means", title_fontsize=8)
  default = f"Mean tolerated pushes against {names[0]}" if n == 1 else "Mean tolerated pushes, one parameter at a time"
  fig.suptitle(title or default, fontsize=10)
  save(fig, path_png)
