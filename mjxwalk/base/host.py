"""What a run ran on: the device, the versions of what computed it, the git revision, and the
process's age (the time a command spent before its work)."""

import os
import subprocess
import sys

import jax
import mujoco
import numpy as np

from mjxwalk.base.constants import VERSION


def git_revision():
  """The checkout's commit; where MJXWALK_COMMIT is set (a copy of the tree on another machine),
  its value; None outside a git checkout without it."""
  if os.environ.get("MJXWALK_COMMIT"):
    return os.environ["MJXWALK_COMMIT"]
  try:
    here = os.path.dirname(os.path.abspath(__file__))
    out = subprocess.run(["git", "-C", here, "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5)
    return out.stdout.strip() or None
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


def processor() -> str:
  """The host's CPU model (Linux: /proc/cpuinfo's "model name"; else platform.processor()), or "":
  the CPU's XLA code, and with it a near-threshold case's outcome, can differ between models
  (docs/performance.md)."""
  try:
    with open("/proc/cpuinfo", encoding="utf-8") as f:
      for line in f:
        if line.startswith("model name"):
          return line.split(":", 1)[1].strip()
  except OSError:
    pass
  import platform

  return platform.processor() or ""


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


# XLA's CPU runtime (jaxlib 0.10.2, on 2 cores) hung, idle and never finishing, on batches this
# size and larger: a sweep's 2,048 slots a device on 2 CPU devices, a calibration's 4,096 rollouts
# on one; 1,024 and 1,536 a device ran (docs/performance.md). A batch's size is layout only: it
# changes no case's outcome.
CPU_HANG_SLOTS = 2048
CPU_MAX_SLOTS = 1024


def batch_slots(chunk: int, devices: int = 1, platform: str = None) -> int:
  """chunk rounded up to a multiple of the device count, and on the CPU at most CPU_MAX_SLOTS a
  device (platform: the default backend's by default)."""
  per = -(-int(chunk) // devices)
  if (platform or jax.default_backend()) == "cpu":
    per = min(per, CPU_MAX_SLOTS)
  return per * devices


def free_memory():
  """(host bytes available, default device's bytes free or None): the host's from /proc/meminfo
  (MemAvailable; None where there is none), a GPU's from its allocator's statistics."""
  host = None
  try:
    with open("/proc/meminfo", encoding="ascii") as f:
      for line in f:
        if line.startswith("MemAvailable:"):
          host = int(line.split()[1]) * 1024
  except (OSError, ValueError):
    pass
  dev = jax.local_devices()[0]
  device = None
  if dev.platform != "cpu":
    try:
      st = dev.memory_stats() or {}
      device = int(st["bytes_limit"]) - int(st.get("bytes_in_use", 0))
    except (KeyError, TypeError, ValueError, RuntimeError):
      device = None
  return host, device
