"""The calibration search's figure: every candidate's loss by generation with the best so far,
and the best-so-far candidate's four mean tolerances beside the paper's."""

import numpy as np

from mjxwalk.base import paper
from mjxwalk.plots.common import COND_STYLE, plt, save


def search(rows, path_png: str):
  """search.png (+ .pdf) from calibrate's rows (gen, index, fitness, the four means)."""
  rows = sorted(rows, key=lambda r: (r["gen"], r["index"]))
  loss = np.array([r["fitness"] for r in rows])
  gen = np.array([r["gen"] for r in rows])
  best_i = np.array([int(np.argmin(loss[: k + 1])) for k in range(loss.size)])
  fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
  a1.scatter(np.arange(loss.size), loss, c=gen, cmap="viridis", s=8, label="candidate (colour: generation)")
  a1.plot(np.arange(loss.size), loss[best_i], "k-", lw=1.5, label="best so far")
  a1.set(xlabel="candidate", ylabel="loss", yscale="log", title=f"CMA-ES search, {loss.size} candidates")
  a1.legend(fontsize=8)
  for cond in ("reset", "no_reset"):
    for d, ls in (("forward", "-"), ("backward", "--")):
      key = f"{cond}_{d}"
      v = np.abs([rows[i][key] for i in best_i])
      st = COND_STYLE[cond]
      a2.plot(np.arange(loss.size), v, ls, color=st["color"], label=f"{d}, {st['label']}")
      a2.axhline(abs(paper.TOLERANCE[cond][d]), color=st["color"], ls=ls, lw=0.8, alpha=0.5)
  a2.set(xlabel="candidate", ylabel="|mean tolerated force| of the best, N", yscale="log")
  a2.set_title("best so far (faint lines: the paper's)", fontsize=10)
  a2.legend(fontsize=7)
  save(fig, path_png)


def scorer_bench(doc, path_png: str):
  """bench.png (+ .pdf) from bench-scorer's document: physics steps per candidate by scorer (the
  cases' own and every slot's, the settle included), and each candidate's loss by each scorer
  against the reference's."""
  names = list(doc["scorers"])
  runs = [doc["scorers"][s] for s in names]
  fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
  x = np.arange(len(names))
  a1.bar(x - 0.2, [r["env_steps_per_candidate"] for r in runs], 0.4, label="cases' steps")
  a1.bar(x + 0.2, [r["slot_steps_per_candidate"] for r in runs], 0.4, label="slots' steps (idle ones too)")
  for i, r in enumerate(runs):
    a1.annotate(f"{r['env_steps_ratio']:.1f}x fewer" if i else "reference", (i - 0.2, r["env_steps_per_candidate"]),
                ha="center", va="bottom", fontsize=8)  # fmt: skip
  a1.set(xticks=x, xticklabels=names, ylabel="physics steps per candidate", yscale="log")
  a1.set_title(f"{doc['candidates']} candidates, {doc['device']}", fontsize=10)
  a1.legend(fontsize=8)
  ref = np.array(doc["scorers"][doc["reference"]]["agreement"]["losses"])
  for s, r in zip(names[1:], runs[1:]):
    ag = r["agreement"]
    a2.scatter(
      ref,
      ag["losses"],
      s=14,
      label=f"{s} (Spearman {ag['loss_spearman']:.2f})" if ag["loss_spearman"] is not None else s,
    )
  lim = [min(ref.min(), 0.05), max(ref.max(), 1.0)]
  a2.plot(lim, lim, "k:", lw=0.8)
  a2.set(xlabel=f"loss, {doc['reference']} scorer", ylabel="loss, other scorer", xscale="log", yscale="log")
  a2.legend(fontsize=8)
  save(fig, path_png)


def slices(rows, best, axes, path_png: str):
  """slices.png (+ .pdf): the loss along each axis through the best (one panel per axis), the
  best's value marked; a loss at or above the no-gait score is drawn at the top."""
  names = sorted(axes)
  cols = 4
  fig, axs = plt.subplots(
    -(-len(names) // cols), cols, figsize=(12, 2.4 * -(-len(names) // cols)), layout="constrained"
  )
  for ax, n in zip(np.ravel(axs), names):
    pts = sorted((r["value"], min(r["loss"], 20.0)) for r in rows if r["axis"] == n)
    ax.plot(*zip(*pts), "o-", ms=3)
    ax.axvline(best["values"][n], color="k", lw=0.8, ls=":")
    ax.axhline(best["fitness"], color="grey", lw=0.6)
    ax.set_title(n, fontsize=9)
    ax.set_yscale("log")
    ax.tick_params(labelsize=7)
  for ax in np.ravel(axs)[len(names) :]:
    ax.axis("off")
  fig.suptitle("loss along each axis through the best (dotted: its value; grey: its loss; capped at 20)", fontsize=10)
  save(fig, path_png)


def front(rows) -> list:
  """The walking rows no other walking row beats on all three: the four means' error (the RMS of
  their log ratios to the paper's, smaller), the forward max/min with reset (larger) and Fig. 5
  with reset (tolerated over fallen); sorted by the means' error."""
  pts = []
  for r in rows:
    if r["fitness"] >= 100.0:  # calibration.NO_GAIT
      continue
    err = float(np.sqrt(np.mean([r[f"loss_{c}_{d}"] for c in ("reset", "no_reset") for d in ("forward", "backward")])))
    pts.append((err, -float(r["forward_ratio"]), float(r["fig5_reset_fell"]), r))
  keep = [p for p in pts if not any(all(q[i] <= p[i] for i in range(3)) and q[:3] != p[:3] for q in pts)]
  return [dict(p[3], means_log_error=p[0]) for p in sorted(keep, key=lambda p: p[0])]


def pareto(rows, path_png: str):
  """pareto.png (+ .pdf): every walking candidate's means' error against its forward max/min with
  reset, marked by Fig. 5's outcome with reset; the front (front) joined; the targets dashed."""
  fig, ax = plt.subplots(figsize=(6.5, 4.5), layout="constrained")
  walk = [r for r in rows if r["fitness"] < 100.0]
  err = lambda r: np.sqrt(np.mean([r[f"loss_{c}_{d}"] for c in ("reset", "no_reset") for d in ("forward", "backward")]))
  for fell, mk, col, lab in (
    (0.0, "o", "tab:blue", "Fig. 5 tolerated with reset"),
    (1.0, "x", "tab:red", "Fig. 5 falls with reset"),
  ):
    pick = [r for r in walk if r["fig5_reset_fell"] == fell]
    ax.scatter([err(r) for r in pick], [r["forward_ratio"] for r in pick], marker=mk, c=col, s=18, label=lab)
  fr = front(rows)
  ax.plot([r["means_log_error"] for r in fr], [r["forward_ratio"] for r in fr], "k-", lw=0.8, label="front")
  ax.axhline(3.0, color="grey", ls="--", lw=0.8)
  ax.axhline(9.1 / 2.2, color="grey", ls=":", lw=0.8)
  ax.axvline(np.log(1.3), color="grey", ls="--", lw=0.8)
  ax.set(xlabel="the four means' error (RMS of ln(mean / paper's))", ylabel="forward max / min with reset")
  ax.set_title(
    f"{len(walk)} walking candidates (dashed: the targets 3 and +-30 %; dotted: the paper's 4.1)", fontsize=9
  )
  ax.legend(fontsize=8)
  save(fig, path_png)


def profiles(doc: dict, axes: dict, path_png: str):
  """profile.png (+ .pdf): per profiled axis, the profile (each point's best scored again), its
  search's own lowest loss and the slice through the centre (others held), the centre's value
  dotted, the band of the profile's minimum plus 3 noise sd shaded; a loss at or above the no-gait
  score in either score drawn at the top (20), with a cross."""
  names = sorted({q["axis"] for q in doc["points"]})
  cols = min(4, len(names))
  rows_n = -(-len(names) // cols)
  fig, axs = plt.subplots(rows_n, cols, figsize=(3 * cols, 2.4 * rows_n), layout="constrained", squeeze=False)
  cap = lambda x: min(x, 20.0)
  sd = doc["noise"]["sd"]
  for ax, n in zip(np.ravel(axs), names):
    pts = sorted((q for q in doc["points"] if q["axis"] == n), key=lambda q: q["value"])
    x = [q["value"] for q in pts]
    ax.plot(x, [cap(q["slice_loss"]) for q in pts], "s:", color="grey", ms=3, lw=0.8, label="slice")
    ax.plot(x, [cap(q["search_loss"]) for q in pts], "^--", color="tab:orange", ms=3, lw=0.8, label="search's lowest")
    prof = [cap(q["loss"]) if max(q["loss"], q["search_loss"]) < 100.0 else 20.0 for q in pts]
    ax.plot(x, prof, "o-", color="tab:blue", ms=4, label="profile (scored again)")
    for q in pts:
      if max(q["search_loss"], q["loss"]) >= 100.0:
        ax.plot(q["value"], 20.0, "x", color="tab:red", ms=7)
    v = doc["verdicts"][n]
    walk = [q["loss"] for q in pts if max(q["loss"], q["search_loss"]) < 100.0]
    if walk and np.isfinite(sd):
      ax.axhspan(min(walk), min(walk) + 3 * sd, color="tab:blue", alpha=0.12, lw=0)
    ax.axvline(doc["identity"]["centre"][n], color="k", lw=0.8, ls=":")
    ax.set_title(f"{n}: {v['verdict']}", fontsize=9)
    ax.set_yscale("log")
    ax.set_xlim(*axes[n])
    ax.tick_params(labelsize=7)
  np.ravel(axs)[0].legend(fontsize=6)
  for ax in np.ravel(axs)[len(names) :]:
    ax.axis("off")
  fig.suptitle(
    f"calibration loss profiles (dotted: the centre; shaded: the profile's minimum + 3 noise sd, sd {sd:.2f};"
    " x: no gait at that value)",
    fontsize=9,
  )
  save(fig, path_png)
