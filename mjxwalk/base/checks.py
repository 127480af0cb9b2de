"""Value checkers shared by the command line (cli/args.py) and the Python API (api.py): each
error is an ArgumentError (a ValueError) whose one line names the argument, the value and what
is allowed, so that a bad value never reaches JAX, numpy or MuJoCo."""

import math
import numbers
import os


class ArgumentError(ValueError):
  """A bad argument value: its message names the argument, the value and what is allowed."""


def number(name: str, value, lo: float = None, hi: float = None, positive: bool = False) -> float:
  """value as a finite float (> 0 with positive, within [lo, hi] where given)."""
  if isinstance(value, bool) or not isinstance(value, (numbers.Real, str)):
    raise ArgumentError(f"{name} must be a number, got {value!r}")
  try:
    v = float(value)
  except ValueError:
    raise ArgumentError(f"{name} must be a number, got {value!r}") from None
  if not math.isfinite(v) or (positive and not v > 0):
    raise ArgumentError(f"{name} must be a finite number{' > 0' if positive else ''}, got {value!r}")
  if (lo is not None and v < lo) or (hi is not None and v > hi):
    raise ArgumentError(f"{name} must lie in [{lo:g}, {hi:g}], got {value!r}")
  return v


def integer(name: str, value, lo: int = 1, hi: int = 1 << 20) -> int:
  """value as an int in [lo, hi] (a string of digits too; not a bool or a fraction)."""
  if isinstance(value, bool) or not isinstance(value, (numbers.Integral, str)):
    raise ArgumentError(f"{name} must be an integer, got {value!r}")
  try:
    v = int(value)
  except ValueError:
    raise ArgumentError(f"{name} must be an integer, got {value!r}") from None
  if not lo <= v <= hi:
    raise ArgumentError(f"{name} must lie in {lo}..{hi}, got {v}")
  return v


def flag(name: str, value) -> bool:
  """value as a bool (True or False only)."""
  if not isinstance(value, bool):
    raise ArgumentError(f"{name} must be True or False, got {value!r}")
  return value


def choice(name: str, value, allowed):
  """value, one of allowed."""
  if not isinstance(value, str) or value not in allowed:
    raise ArgumentError(f"{name} {value!r} is not allowed; allowed: {', '.join(map(str, allowed))}")
  return value


def path(name: str, value, optional: bool = False):
  """value as a path string (str or os.PathLike); None where optional."""
  if value is None and optional:
    return None
  if not isinstance(value, (str, os.PathLike)) or not os.fspath(value):
    raise ArgumentError(f"{name} must be a path (str or os.PathLike), got {value!r}")
  return os.fspath(value)
