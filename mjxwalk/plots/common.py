"""What every figure shares: matplotlib without a display, saving PNG + PDF, the colours."""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402, F401  (re-exported: every figure module draws with it)

LEG_COLORS = ("tab:red", "tab:green")


def save(fig, path_png: str):
  """Saves a figure as PNG and PDF next to each other, creating the folder."""
  os.makedirs(os.path.dirname(os.path.abspath(path_png)), exist_ok=True)
  fig.savefig(path_png, dpi=120, bbox_inches="tight")
  fig.savefig(os.path.splitext(path_png)[0] + ".pdf", bbox_inches="tight")
  plt.close(fig)


COND_STYLE = {
  "reset": dict(color="tab:blue", marker="o", label="with phase reset"),
  "no_reset": dict(color="tab:orange", marker="s", label="without phase reset"),
}
