"""Numbers shared across the package, defined once (SI units, radians)."""

import math

TWO_PI = 2.0 * math.pi
MIN_STEP_S = 0.15  # s: no step of the biped is shorter; sizes the heel-strike record of a walk
VERSION = "0.1.0"


def strike_capacity(seconds: float) -> int:
  """How many heel strikes a walk of `seconds` can hold (rollout.init_summary's max_strikes)."""
  return int(seconds / MIN_STEP_S) + 8
