"""A sweep run as shipped and with named changes patched in, side by side: each run a process of its
own, the modes alternating, one JSON line per run (the manifest's timings, the stream's tail, the
cases that walked all steps_after strikes, the Python traces of MJX's step).

Modes (patched at trace time, in the run's process):
  new       as shipped
  order     the queue in the table's order (sweep.queue_order: hardest push first)
  rule      the converged exit with the band alone (rollout.BAND_WIDE = 0: no shifted-gait rule)
  old       order and rule: the stream of session 8
  notraces  no traced programs kept on disk (cli.trace_folder: tracing anew each run)
  single    one device's arrays on that device with no mesh (sweep._sharding; one device only)

Caches: each --cold run starts from an empty MJXWALK_CACHE; --warm runs keep one cache per mode
(--shared: one for all modes, not with rule or old, whose patched programs the kept traces' key
does not see), warmed by a run of each mode first; --off runs use MJXWALK_CACHE=off. Order of the
runs: --off, then --cold, then --warm, each N times over the modes.

Usage: python scripts/sweep_ab.py CONFIG MODE,MODE[,...] [--cold N] [--warm N] [--shared]
       [--off N] [KEY=VALUE ...], the pairs replacing the default protocol overrides (fast
       protocol, CPU settle, tail 4). What the README's sessions ran:
  kept traces (session 7):   sweeps/tiny.toml notraces,new --cold 2 --warm 3 --shared
  stream changes (session 9): sweeps/fidelity_cpu.toml new,order,rule,old --warm 1
                              solver_iterations=2 ls_iterations=4 converge_strikes=4
  one-device layout (10):    sweeps/tiny.toml new,single --off 2   (XLA_FLAGS=...device_count=1)
On a GPU add chunk=16384 tail_chunk=2048 to the fast protocol."""
import argparse, json, os, subprocess, sys, tempfile

RUN = r"""
import json, sys, time
t0 = time.perf_counter()
import jax
from mjxwalk import cli, physics, rollout, sweep
mode, config, out, *proto = sys.argv[1:]
traces = []
forward = physics.forward
physics.forward = lambda m, d, linalg="mjx": traces.append(1) or forward(m, d, linalg)
if mode in ("order", "old"):
  sweep.queue_order = lambda cases, pending: list(pending)
if mode in ("rule", "old"):
  rollout.BAND_WIDE = 0.0
if mode == "notraces":
  cli.trace_folder = lambda: None
if mode == "single":
  from jax.sharding import SingleDeviceSharding
  assert len(jax.local_devices()) == 1, "mode single: one device only"
  one = SingleDeviceSharding(jax.local_devices()[0])
  sweep._sharding = lambda devs=None, plain=None: (one, one, 1)
cli.main(["sweep", config, "--out", out, "--quiet"] + [a for kv in proto for a in ("--protocol", kv)])
m = json.load(open(out + "/manifest.json"))
t = m["timings"]
res = sweep.read_results_csv(out + "/results.csv")
walked_all = int(((res["status"] == "tolerated") & (res["steps_after"] >= m["spec"]["steps_after"])).sum())
keys = ("setup_s", "settle_trace_s", "advance_trace_s", "advance_compile_s", "precompile_s", "settle_s", "stream_s",
        "windows", "busy_steps", "slot_utilisation", "effective_env_steps_per_s", "total_s")
print(json.dumps(dict(mode=mode, command_s=round(time.perf_counter() - t0, 2), step_traces=len(traces),
                      walked_all=walked_all, tail=[r[1] for r in t["window_log"]["rows"]][-6:],
                      **{k: round(t[k], 2) for k in keys if k in t})))
"""

MODES = ("new", "order", "rule", "old", "notraces", "single")


def main(argv):
  ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
  ap.add_argument("config")
  ap.add_argument("modes", type=lambda s: s.split(","))
  ap.add_argument("--cold", type=int, default=0)
  ap.add_argument("--warm", type=int, default=0)
  ap.add_argument("--shared", action="store_true")
  ap.add_argument("--off", type=int, default=0)
  ap.add_argument("proto", nargs="*")
  a = ap.parse_intermixed_args(argv)
  bad = [m for m in a.modes if m not in MODES]
  if bad:
    ap.error(f"modes: {bad} not among {', '.join(MODES)}")
  if a.shared and {"rule", "old"} & set(a.modes):
    ap.error("--shared: modes rule and old need caches of their own (the kept traces' key does not see the patch)")
  proto = a.proto or ["solver_iterations=2", "ls_iterations=4", "settle_device=cpu", "tail_chunk=4"]
  results = {}
  with tempfile.TemporaryDirectory() as tmp:
    def run(mode, cache, phase):
      out = os.path.join(tmp, "out")
      subprocess.run(["rm", "-rf", out])
      r = subprocess.run([sys.executable, "-c", RUN, mode, a.config, out, *proto], capture_output=True, text=True,
                         env=dict(os.environ, MJXWALK_CACHE=cache))
      line = [l for l in r.stdout.splitlines() if l.startswith('{"mode"')]
      print(json.dumps(dict(json.loads(line[0]), phase=phase)) if line else r.stderr[-2000:], flush=True)
      if line:
        results.setdefault(mode, open(os.path.join(out, "results.csv")).read())

    for _ in range(a.off):
      for mode in a.modes:
        run(mode, "off", "off")
    for rep in range(a.cold):
      for mode in a.modes:
        cache = os.path.join(tmp, f"cold{rep}_{mode}")
        run(mode, cache, "cold")
    warm_cache = lambda mode: os.path.join(tmp, "warm" if a.shared else f"warm_{mode}")
    if a.warm:
      for mode in a.modes:
        run(mode, warm_cache(mode), "warmup")
    for _ in range(a.warm):
      for mode in a.modes:
        run(mode, warm_cache(mode), "warm")
  print("same results in every mode" if len(set(results.values())) == 1 else "results differ between modes")


if __name__ == "__main__":
  main(sys.argv[1:])
