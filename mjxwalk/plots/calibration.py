"""The calibration search's figure: every candidate's loss by generation with the best so far,
and the best-so-far candidate's four mean tolerances beside the paper's."""

import numpy as np

from mjxwalk import paper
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
