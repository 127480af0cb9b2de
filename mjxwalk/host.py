"""What a run ran on: the device, the versions of what computed it, the git revision, and the
process's age (the time a command spent before its work)."""

import os
import subprocess
import sys

import jax
import mujoco
import numpy as np

from mjxwalk.constants import VERSION


def git_revision():
  try:
    here = os.path.dirname(os.path.abspath(__file__))
    return (
      subprocess.run(["git", "-C", here, "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5).stdout.strip()
      or None
    )
  except Exception:
    return None


def versions():
  return dict(
    mjxwalk=VERSION,
    jax=jax.__version__,
    jaxlib=getattr(jax.lib, "__version__", None) or __import__("jaxlib").__version__,
    mujoco=mujoco.__version__,
    numpy=np.__version__,
    python=sys.version.split()[0],
  )


def process_age():
  """Seconds since this process started (Linux: /proc), or None where that is not known: what a
  command spent before the sweep (Python's start, the imports, the backends' start)."""
  try:
    with open("/proc/self/stat") as f:
      start_ticks = int(f.read().rsplit(")", 1)[1].split()[19])  # field 22, starttime
    with open("/proc/uptime") as f:
      uptime = float(f.read().split()[0])
    return uptime - start_ticks / os.sysconf("SC_CLK_TCK")
  except (OSError, ValueError, IndexError):
    return None


def device_name():
  d = jax.local_devices()
  return f"{len(d)} x {d[0].device_kind} ({d[0].platform})"
