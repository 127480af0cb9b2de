"""A guard for a known XLA:CPU miscompile, applied before JAX's CPU backend starts.

jaxlib 0.10.2's XLA:CPU fuses a sum inside a sum (as in `sum_n psi_n (sum_k w_nk v_k)`, the DMP
forcing as first written) into one YNNPACK fusion. Vmapped over more than 326 lanes with an
unbatched operand, every lane from 327 on got the inner sums of lane (b mod 327): wrong results,
no error (docs/numerics.md; upstream, jax-ml/jax#39103 reads alike). jaxlib 0.10.1 and 0.11 are
right. On 0.10.2 the guard adds `--xla_cpu_experimental_ynn_fusion_type=` (no YNNPACK fusions) to
XLA_FLAGS, which XLA reads once, when its first backend starts; mjxwalk's import calls it. A user
who set that flag keeps their value; a backend started before mjxwalk was imported cannot be
changed (`describe` says so, and `tests/test_compiler.py`'s canary fails there).
"""

import os
from importlib import metadata

BAD_JAXLIB = frozenset({"0.10.2"})
YNN_OFF = "--xla_cpu_experimental_ynn_fusion_type="
_FLAG = YNN_OFF.rstrip("=")


def jaxlib_version():
  """The installed jaxlib's version, or None without one."""
  try:
    return metadata.version("jaxlib")
  except metadata.PackageNotFoundError:
    return None


def guarded_flags(jaxlib: str | None, flags: str) -> str:
  """XLA_FLAGS `flags` with YNNPACK fusions off where `jaxlib` is a known-bad release and the flag
  is not set already (the user's own value stands). Other releases get `flags` unchanged: a jaxlib
  that does not know the flag refuses to start with it."""
  if jaxlib not in BAD_JAXLIB or _FLAG in flags:
    return flags
  return f"{flags} {YNN_OFF}".strip()


def _backend_started() -> bool:
  try:
    from jax._src import xla_bridge

    return bool(getattr(xla_bridge, "_backends", {}))
  except Exception:  # noqa: BLE001 (a JAX without this private name: assume not started)
    return False


def apply(environ=os.environ) -> bool:
  """Sets the guard's XLA_FLAGS in `environ` (before a backend starts). True where it added the flag."""
  old = environ.get("XLA_FLAGS", "")
  new = guarded_flags(jaxlib_version(), old)
  if new != old:
    environ["XLA_FLAGS"] = new
  return new != old


def describe() -> str:
  """One line: the jaxlib, whether it is a known-bad release, and whether XLA_FLAGS carries the guard."""
  v = jaxlib_version()
  if v not in BAD_JAXLIB:
    return f"jaxlib {v}: no known miscompile"
  on = _FLAG in os.environ.get("XLA_FLAGS", "")
  return f"jaxlib {v}: YNNPACK fusions {'off' if on else 'ON: wrong results possible'} in XLA_FLAGS"


def apply_or_warn():
  """`apply`, warning where a JAX backend had started already (its flags are fixed: the guard is late)."""
  import warnings

  started = _backend_started()
  if apply() and started:
    warnings.warn(
      f"mjxwalk: jaxlib {jaxlib_version()} miscompiles vmapped nested sums on the CPU, and JAX started"
      f" before mjxwalk could turn YNNPACK fusions off: set XLA_FLAGS={YNN_OFF} before importing jax",
      RuntimeWarning,
      stacklevel=3,
    )
