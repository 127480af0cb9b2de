"""reset-trial's figure: each search's best score against the evaluations spent, the held-out
tolerances per strike-clock phase, and the best curves g(e)."""

import warnings

import numpy as np

from mjxwalk.cycle import reset_trial
from mjxwalk.plots.common import plt, save

ARM_COLORS = {"alpha": "tab:blue", "linear": "tab:green", "curve": "tab:red", "paper": "k", "no_reset": "tab:gray"}


def trial(doc: dict, path: str):
  """trial.png (and .pdf) from a trial.json document."""
  with warnings.catch_warnings():  # a phase no start visited: a gap in its line
    warnings.simplefilter("ignore", RuntimeWarning)
    _trial(doc, path)


def _trial(doc: dict, path: str):
  fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
  pop = doc["identity"]["population"]
  for i, s in enumerate(doc["searches"]):
    rows = sorted((r for r in doc["trace"] if r["search"] == i), key=lambda r: (r["gen"], r["index"]))
    best = np.maximum.accumulate([r["score"] if np.isfinite(r["score"]) else -np.inf for r in rows])
    ax[0].step(np.arange(1, len(rows) + 1), best, where="post", color=ARM_COLORS[s["arm"]],
               ls=("-", "--", ":", "-.")[s["seed"] % 4], label=f"{s['arm']}, seed {s['seed']}")  # fmt: skip
  ax[0].set(xlabel=f"evaluations (population {pop})", ylabel="best score so far: log(mean fwd) + log(mean bwd)",
            title="search at equal budget (searched protocol)")  # fmt: skip
  ax[0].legend(fontsize=7)
  ph = np.asarray(doc["held_out_protocol"]["phases"])
  starts = doc["protocol"]["starts"]
  for g in doc["held_out"]:
    if g["seed"] > 0:
      continue
    per = lambda k: np.nanmean(
      np.where(np.asarray(g["visited"]), np.asarray(g[k], float), np.nan).reshape(-1, starts), axis=1
    )
    kw = dict(color=ARM_COLORS[g["arm"]], marker="o", ms=3)
    ax[1].plot(ph, per("forward"), label=g["name"], **kw)
    ax[1].plot(ph, -per("backward"), **kw)
  ax[1].axhline(0, color="k", lw=0.5)
  ax[1].set(xlabel="push phase: 2 pi (time since left heel strike) / stride [rad]", ylabel="tolerated push [N]",
            title=f"held out (mean over {starts} start(s); seed 0)")  # fmt: skip
  ax[1].legend(fontsize=7)
  e = np.linspace(-np.pi, np.pi, 361)[:-1]
  for g in doc["held_out"]:
    if g["arm"] in ("alpha", "linear", "curve"):
      ch = g["changes"]
      first = g["seed"] == 0
      ax[2].plot(e, reset_trial.curve(ch, e) + ch["alpha"], color=ARM_COLORS[g["arm"]], lw=1.5 if first else 0.7,
                 label=g["name"] if first else None)  # fmt: skip
  ax[2].axhline(0, color="k", lw=1, label="paper's reset (alpha 0)")
  ax[2].set(xlabel="phase error e at the heel strike [rad]", ylabel="alpha + g(e) [rad]", title="best curves")
  ax[2].legend(fontsize=7)
  fig.suptitle(f"designed resetting curve against the best alpha: {doc['budget']['per_search']} evaluations per search")
  save(fig, path)
