"""How a command sets up JAX before it runs: CPU devices, the caches, the backends, the core."""

import os
import threading


def use_all_cpu_cores():
  """On the CPU, one XLA host device per core, so sweeps shard over all cores (set before jax starts).

  Harmless on a GPU machine: it only adds CPU devices, and the default backend stays the GPU.
  """
  flags = os.environ.get("XLA_FLAGS", "")
  if "xla_force_host_platform_device_count" not in flags:  # read when the CPU backend starts
    n = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    os.environ["XLA_FLAGS"] = f"{flags} --xla_force_host_platform_device_count={n}".strip()


def _cache_folder():
  where = os.environ.get("MJXWALK_CACHE", os.path.join(os.path.expanduser("~"), ".cache", "mjxwalk", "xla"))
  return None if where == "off" else where


def trace_folder():
  """Where a sweep keeps its traced programs (aot.trace): MJXWALK_CACHE/traces, or None ("off")."""
  where = _cache_folder()
  return None if where is None else os.path.join(where, "traces")


def use_compilation_cache():
  """JAX's persistent compilation cache in MJXWALK_CACHE (default ~/.cache/mjxwalk/xla; "off":
  none), so a second sweep or benchmark of the same shapes skips XLA's compile."""
  where = _cache_folder()
  if where is None:
    return
  import jax

  jax.config.update("jax_compilation_cache_dir", where)
  jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)  # the small programs too (setup, refill)


def start_backends():
  """Starts JAX's backends in a thread and returns it: a GPU's (its driver, context and memory
  pool: seconds) comes up while this thread imports MJX and reads the config. The first call that
  needs a device waits for it (JAX starts its backends once, under a lock), and raises what
  starting them raised."""
  import jax

  def start():
    try:
      jax.devices()
    except Exception:  # noqa: BLE001 (raised again, in the main thread, by the call that needs a device)
      pass

  t = threading.Thread(target=start, name="mjxwalk-backends", daemon=True)
  t.start()
  return t


def pin_to_one_core(core=None):
  """Pins this process (and the threads XLA starts later) to one core: for a 1 kHz loop, XLA's
  thread pool handing tiny ops between cores costs more than the ops (p50 ~140 us -> ~30 us here)."""
  if hasattr(os, "sched_setaffinity"):
    cores = sorted(os.sched_getaffinity(0))
    target = {cores[-1] if core is None else core}
    tids = os.listdir("/proc/self/task") if os.path.isdir("/proc/self/task") else ["0"]
    for tid in tids:  # threads already started (XLA's pools) as well as this one
      try:
        os.sched_setaffinity(int(tid), target)
      except OSError:
        pass
