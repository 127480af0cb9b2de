"""One device laid out on a mesh (as shipped) against a plain single-device layout, on a sweep, cold
(no caches), each run in its own process, alternating: how many times MJX's step is traced in
Python, and the sweep's timings. With the mesh the kernel traces the step again (the mesh's axis is
part of every traced type, and the CPU settle's trace carries none); without it, it reuses the
settle's. Usage (one CPU device):
XLA_FLAGS=--xla_force_host_platform_device_count=1 python scripts/mesh_ab.py [CONFIG [REPS [KEY=VALUE ...]]]
(defaults sweeps/tiny.toml, 2, and the fast protocol with the CPU settle and tail 4, which the pairs
replace); on one GPU: python scripts/mesh_ab.py sweeps/fig3.toml 2 solver_iterations=2
ls_iterations=4 converge_strikes=4 settle_device=cpu chunk=16384 tail_chunk=2048."""
import json, os, subprocess, sys, tempfile

RUN = r"""
import json, sys, time
import jax, numpy as np
from jax.sharding import SingleDeviceSharding
from mjxwalk import cli, physics, sweep
mode, config, out, *proto = sys.argv[1:]
traces = []
forward = physics.forward
physics.forward = lambda m, d, linalg="mjx": traces.append(1) or forward(m, d, linalg)
assert len(jax.local_devices()) == 1, "one device only"
if mode == "single":
  one = SingleDeviceSharding(jax.local_devices()[0])
  sweep._sharding = lambda n_cases: (one, one, 1)
t0 = time.perf_counter()
cli.main(["sweep", config, "--out", out, "--quiet"] + [a for kv in proto for a in ("--protocol", kv)])
t = json.load(open(out + "/manifest.json"))["timings"]
print(json.dumps(dict(mode=mode, step_traces=len(traces), command_s=round(time.perf_counter() - t0, 2),
                      **{k: round(t[k], 2) for k in ("settle_trace_s", "advance_trace_s", "advance_compile_s",
                                                     "precompile_s", "total_s")})))
"""

config = sys.argv[1] if len(sys.argv) > 1 else "sweeps/tiny.toml"
reps = int(sys.argv[2]) if len(sys.argv) > 2 else 2
proto = sys.argv[3:] or ["solver_iterations=2", "ls_iterations=4", "settle_device=cpu", "tail_chunk=4"]
env = dict(os.environ, MJXWALK_CACHE="off")
results = {}
with tempfile.TemporaryDirectory() as tmp:
  for rep in range(reps):
    for mode in ("mesh", "single"):
      out = os.path.join(tmp, f"{mode}{rep}")
      r = subprocess.run([sys.executable, "-c", RUN, mode, config, out, *proto], env=env, capture_output=True, text=True)
      line = [l for l in r.stdout.splitlines() if l.startswith('{"mode"')]
      print(line[0] if line else r.stderr[-2000:], flush=True)
      if os.path.exists(os.path.join(out, "results.csv")):
        results.setdefault(mode, open(os.path.join(out, "results.csv")).read())
print("same results" if len(set(results.values())) == 1 else "results differ")
