"""Figures (matplotlib, a shell over the engines' results): every figure saves a PNG and a PDF."""

from mjxwalk.plots import stability  # noqa: F401  (the limit-cycle figures)
from mjxwalk.plots.common import COND_STYLE, LEG_COLORS, save  # noqa: F401
from mjxwalk.plots.maps import compare_map, durations_map, fig3, ground_sweep_figure, impulse_map, survival_map  # noqa: F401
from mjxwalk.plots.studies import means_vs_param, period_vs_alpha, study_heatmaps  # noqa: F401
from mjxwalk.plots.walks import (  # noqa: F401
  course_figure,
  draw_stick,
  gait_figure,
  gif,
  hw_figure,
  response_figure,
  stick_points,
  strip_figure,
)
