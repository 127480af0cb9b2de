"""`mjxwalk scaling`: the same sweep on 1, 2, 4, ... devices of one host, one process per count.

Each count runs `mjxwalk sweep CONFIG` in a fresh process that sees that many devices (GPUs via
CUDA_VISIBLE_DEVICES, or forced host CPU devices where there is no GPU), then reads its manifest:
wall time, env-steps/s and parallel efficiency (speed-up over one device / devices), and checks
that every case's outcome equals the one-device run's.
"""

import json
import os
import subprocess
import sys

from mjxwalk.engine import sweep
from mjxwalk.results import store


def device_env(n: int, gpus: bool) -> dict:
  """The environment of a sweep process that sees n devices."""
  env = dict(os.environ)
  if gpus:
    env["CUDA_VISIBLE_DEVICES"] = ",".join(str(i) for i in range(n))
  else:
    flags = " ".join(f for f in env.get("XLA_FLAGS", "").split() if "device_count" not in f)
    env.update(JAX_PLATFORMS="cpu", XLA_FLAGS=f"{flags} --xla_force_host_platform_device_count={n}".strip())
  return env


def gpu_count() -> int:
  """GPUs on this host (nvidia-smi -L), without starting JAX here: a JAX that took the GPUs in this
  process would leave the sweep processes no memory."""
  try:
    r = subprocess.run(["nvidia-smi", "-L"], capture_output=True, text=True, timeout=30)
  except (OSError, subprocess.SubprocessError):
    return 0
  return sum(line.startswith("GPU ") for line in r.stdout.splitlines()) if r.returncode == 0 else 0


def run(config: str, counts, out: str, gpus: bool, protocol=(), timeout_s: float = None) -> dict:
  """Runs the sweep once per device count into out/devices_<n>; returns the scaling document."""
  runs, ref = [], None
  for n in counts:
    folder = os.path.join(out, f"devices_{n}")
    cmd = [sys.executable, "-m", "mjxwalk.cli", "sweep", config, "--out", folder, "--quiet"]
    for p in protocol:
      cmd += ["--protocol", p]
    r = subprocess.run(cmd, env=device_env(n, gpus), capture_output=True, text=True, timeout=timeout_s)
    if r.returncode != 0:
      raise sweep.SweepError(f"sweep on {n} device(s) failed (exit {r.returncode}):\n{r.stderr[-2000:]}")
    with open(os.path.join(folder, "manifest.json")) as f:
      man = json.load(f)
    if man["devices"] != n:
      raise sweep.SweepError(f"asked for {n} device(s), the sweep saw {man['devices']} ({man['device']})")
    table = store.read_results_csv(os.path.join(folder, "results.csv"))
    if ref is None:
      ref = table
    differ = int(((table["status"] != ref["status"]) | (table["steps_after"] != ref["steps_after"])).sum())
    t = man["timings"]
    runs.append(
      dict(
        gpus=n,
        devices=man["device"],
        cases=man["cases"],
        wall_s=t["total_s"],
        stream_s=t["stream_s"],
        env_steps_per_s=t["slot_steps"] / t["stream_s"],
        cases_differing=differ,
        same_outcomes=differ == 0,
      )
    )
    print(
      f"  {n} device(s): {runs[-1]['wall_s']:.1f} s, {runs[-1]['env_steps_per_s']:,.0f} env-steps/s, "
      f"{runs[-1]['cases_differing']} cases differ from 1 device",
      flush=True,
    )
  one = next((r for r in runs if r["gpus"] == 1), runs[0])
  for r in runs:  # speed-up over the one-device run (the first count if 1 is not among them)
    r["speedup"] = one["wall_s"] / r["wall_s"] * one["gpus"]
    r["efficiency"] = r["speedup"] / r["gpus"]
  return dict(config=config, device_kind="gpu" if gpus else "cpu (forced host devices)", runs=runs)


def plot(doc, path_png):
  """Speed-up against device count, the ideal line beside it."""
  import matplotlib.pyplot as plt

  from mjxwalk import plots

  n = [r["gpus"] for r in doc["runs"]]
  fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
  ax.plot(n, n, "--", color="0.6", label="ideal")
  ax.plot(n, [r["speedup"] for r in doc["runs"]], "o-", label="sweep wall time")
  for r in doc["runs"]:
    ax.annotate(
      f"{100 * r['efficiency']:.0f} %",
      (r["gpus"], r["speedup"]),
      textcoords="offset points",
      xytext=(6, -12),
      fontsize=8,
    )
  ax.set_xlabel("devices")
  ax.set_ylabel("speed-up over 1 device")
  ax.set_xticks(n)
  ax.set_title(f"{os.path.basename(doc['config'])}: {doc['runs'][0]['cases']:,} cases, {doc['device_kind']}")
  ax.grid(alpha=0.3)
  ax.legend()
  plots.save(fig, path_png)
